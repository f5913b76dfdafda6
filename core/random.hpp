#pragma once
// Platform-independent random numbers from a seed. The standard library's distributions
// (std::normal_distribution and friends) are implementation-defined, so the same seed would give
// other numbers with another standard library; these give the same bits everywhere.
#include <cstdint>

#include "core/seeds.hpp"

namespace sm7 {

// The standard normal's quantile function: Acklam's rational approximation (|relative error| <
// 1.2e-9) refined by one Halley step. p in (0, 1).
double inverse_normal_cdf(double p);

// A counter-based generator: draw k is mix64 of the k-th step of a Weyl sequence from the seed.
class CounterRng {
 public:
  explicit CounterRng(std::uint64_t seed) : state_(seed) {}
  // Uniform in [0, 1), 53 random bits.
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  // Standard normal (mean 0, sigma 1), by inversion of a uniform in (0, 1).
  double normal() {
    return inverse_normal_cdf((static_cast<double>(next() >> 11) + 0.5) * 0x1.0p-53);
  }

 private:
  std::uint64_t next() { return mix64(state_ += 0x9E3779B97F4A7C15ULL); }
  std::uint64_t state_;
};

}  // namespace sm7
