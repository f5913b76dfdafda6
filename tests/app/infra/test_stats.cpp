// app/infra/stats: the summary statistics every report and the benchmark share, against values
// worked out by hand.
#include <gtest/gtest.h>

#include <cmath>

#include "app/infra/format.hpp"
#include "app/infra/stats.hpp"

namespace sm7::app {
namespace {

TEST(Stats, OfAListAgainstHandComputedValues) {
  // 1, 2, 3, 4: mean 2.5; sample variance (2.25 + 0.25 + 0.25 + 2.25) / 3 = 5/3; mean square 7.5.
  const Stats s = stats_of({2.0, 4.0, 1.0, 3.0});
  EXPECT_EQ(s.n, 4);
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_DOUBLE_EQ(s.std, std::sqrt(5.0 / 3.0));
  EXPECT_DOUBLE_EQ(s.min, 1.0);
  EXPECT_DOUBLE_EQ(s.max, 4.0);
  EXPECT_DOUBLE_EQ(s.rms, std::sqrt(7.5));
}

TEST(Stats, OneValueHasNoSpreadAndNoneGiveNulls) {
  const Stats one = stats_of({0.7});
  EXPECT_EQ(one.std, 0.0);
  EXPECT_EQ(to_json(one)["mean"], 0.7);
  const Json none = to_json(stats_of({}));
  EXPECT_EQ(none["n"], 0);
  for (const char* k : {"mean", "std", "min", "max"}) EXPECT_TRUE(none[k].is_null()) << k;
  EXPECT_TRUE(std::isnan(value_or_nan(stats_of({}), 0.0)));
}

TEST(Median, OddEvenAndEmpty) {
  EXPECT_EQ(median({3.0, 1.0, 2.0}), 2.0);
  EXPECT_EQ(median({4.0, 1.0, 3.0, 2.0}), 2.5);
  EXPECT_TRUE(std::isnan(median({})));
}

TEST(Fixed, DecimalsAndNonNumbers) {
  EXPECT_EQ(fixed(0.5426, 3), "0.543");
  EXPECT_EQ(fixed(std::nan(""), 3), "-");
  EXPECT_EQ(fixed(Json(nullptr), 2), "-");
  EXPECT_EQ(fixed(Json(1.0), 2), "1.00");
}

TEST(Counted, PluralUnlessOne) {
  EXPECT_EQ(counted(1, "trial"), "1 trial");
  EXPECT_EQ(counted(0, "sample"), "0 samples");
  EXPECT_EQ(counted(2, "image"), "2 images");
}

}  // namespace
}  // namespace sm7::app
