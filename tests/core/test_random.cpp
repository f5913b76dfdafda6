// core/: seeds and the platform-independent random numbers. The generator's streams are pinned to
// values computed independently (splitmix64's published reference output), and the normal draws
// are checked against the standard normal's moments and quantiles.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/random.hpp"
#include "core/seeds.hpp"

namespace sm7 {
namespace {

TEST(Mix64, MatchesSplitMix64ReferenceOutput) {
  // splitmix64 seeded with 1234567 (state += golden ratio, then the finaliser): the first outputs
  // of the reference implementation (Vigna's splitmix64.c).
  std::uint64_t state = 1234567;
  const std::uint64_t expected[] = {6457827717110365317ULL, 3203168211198807973ULL,
                                    9817491932198370423ULL};
  for (const std::uint64_t e : expected) {
    EXPECT_EQ(mix64(state), e);
    state += 0x9E3779B97F4A7C15ULL;
  }
}

TEST(DeriveSeed, DependsOnEveryPartOfThePath) {
  const std::uint64_t a = derive_seed(7, {1, 2, 3});
  EXPECT_EQ(a, derive_seed(7, {1, 2, 3}));
  EXPECT_NE(a, derive_seed(8, {1, 2, 3}));
  EXPECT_NE(a, derive_seed(7, {1, 2, 4}));
  EXPECT_NE(a, derive_seed(7, {2, 1, 3}));  // order matters
  EXPECT_NE(a, derive_seed(7, {1, 2}));
}

TEST(CounterRng, UniformIsTheMixOfAWeylSequence) {
  // An independent computation of the same definition: draw k = mix64(seed + k * golden) >> 11.
  CounterRng rng(42);
  for (int k = 1; k <= 5; ++k) {
    const std::uint64_t bits = mix64(42 + static_cast<std::uint64_t>(k) * 0x9E3779B97F4A7C15ULL);
    EXPECT_EQ(rng.uniform(), static_cast<double>(bits >> 11) * 0x1.0p-53);
  }
}

TEST(CounterRng, NormalHasTheStandardNormalsMoments) {
  CounterRng rng(2024);
  constexpr int n = 200000;
  double sum = 0, sum2 = 0, sum4 = 0;
  int below_minus_one = 0;
  for (int i = 0; i < n; ++i) {
    const double z = rng.normal();
    ASSERT_TRUE(std::isfinite(z));
    sum += z, sum2 += z * z, sum4 += z * z * z * z;
    below_minus_one += z < -1.0;
  }
  // Standard errors for n = 2e5: mean 1/sqrt(n) = 0.0022; mean of Z^2 sqrt(2/n) = 0.0032; mean of
  // Z^4 sqrt((105 - 9)/n) = 0.022 (E Z^8 = 105); P(Z < -1) =
  // 0.158655 with standard error 0.0008. Tolerances are 5 standard errors.
  EXPECT_NEAR(sum / n, 0.0, 0.011);
  EXPECT_NEAR(sum2 / n, 1.0, 0.016);
  EXPECT_NEAR(sum4 / n, 3.0, 0.11);
  EXPECT_NEAR(static_cast<double>(below_minus_one) / n, 0.158655, 0.004);
}

TEST(InverseNormalCdf, MatchesKnownQuantiles) {
  // Quantiles of the standard normal to 12 digits (tables of Phi^-1).
  EXPECT_NEAR(inverse_normal_cdf(0.5), 0.0, 1e-12);
  EXPECT_NEAR(inverse_normal_cdf(0.975), 1.959963984540, 1e-9);
  EXPECT_NEAR(inverse_normal_cdf(0.025), -1.959963984540, 1e-9);
  EXPECT_NEAR(inverse_normal_cdf(0.841344746069), 1.0, 1e-9);
  EXPECT_NEAR(inverse_normal_cdf(1e-6), -4.753424308823, 1e-8);
}

}  // namespace
}  // namespace sm7
