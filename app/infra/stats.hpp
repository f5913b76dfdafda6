#pragma once
// Summary statistics of a list of values, one definition for every report and the benchmark.
#include <limits>
#include <vector>

#include "app/infra/json_util.hpp"

namespace sm7::app {

struct Stats {
  int n = 0;
  double mean = 0.0, std = 0.0, min = 0.0, max = 0.0;  // std: sample standard deviation (n − 1)
  double rms = 0.0;                                    // sqrt(mean of squares)
};
// Sums run in the order of the values, so the same list gives the same bits.
Stats stats_of(const std::vector<double>& values);
// One of s's fields (value_or_nan(s, s.mean)), or NaN when s has no values.
inline double value_or_nan(const Stats& s, double value) {
  return s.n ? value : std::numeric_limits<double>::quiet_NaN();
}
// {"n", "mean", "std", "min", "max"}; nulls when n == 0.
Json to_json(const Stats& s);

// The middle value (the mean of the two middle ones for an even count); NaN when empty.
double median(std::vector<double> values);

}  // namespace sm7::app
