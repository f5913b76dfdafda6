#pragma once
// `sm7sim bench -o DIR [--baseline FILE] [--update-baseline]`: the scenario benchmark that gates
// algorithm changes in CI. A fixed suite (bench_suite()) runs in this process, one trial after the
// other, and DIR/bench.json gets per condition the placement error (9), the fit error (8), the
// detector's centre error against ground truth, frames per second and where the time went.
//
// Against a baseline (bench/baseline.json is the committed one) it prints old, new and change and
// fails (exit 1) when accuracy regresses beyond kAccuracyRelTol / kAccuracyAbsTol, or when a
// condition's time per trial, as a ratio to a reference workload timed in the same run, grew by
// more than kTimeRatioFactor. --update-baseline writes this run as the new baseline instead.
#include <string>
#include <vector>

namespace sm7::app {

// Accuracy gate: a metric where larger is worse fails when new > old + kAccuracyAbsTol +
// kAccuracyRelTol * |old|. The results are deterministic for a given build (same seeds, same
// images), so any change is real; the allowance only absorbs floating-point differences between
// compilers and CPUs (llvmpipe's vector paths, libm), and it is 4x below the ±0.01 mm spread
// between noise trials, so a change that worsens placement by one trial's noise fails. Counts
// (trials placed, detections) must not drop at all.
inline constexpr double kAccuracyRelTol = 0.005;
inline constexpr double kAccuracyAbsTol = 0.0005;  // mm or px
// Timing gate: (seconds per trial) / (reference workload seconds), new over old, above this fails.
// Wide because CI machines are shared: on this 2-core machine with another job running the ratio
// moved by up to ~1.6x between runs of the same build (llvmpipe renders with every core, the
// reference uses one).
inline constexpr double kTimeRatioFactor = 3.0;

struct BenchOptions {
  std::string out_dir;
  std::string baseline;  // empty: no comparison
  bool update_baseline = false;
  int trials = 3;                       // per condition; part of the suite (a baseline must match)
  std::vector<std::string> conditions;  // a subset of the suite's conditions; empty = all
};

// The suite's condition names (paper conditions of the default scene).
std::vector<std::string> bench_suite();

int run_bench(const BenchOptions& options);

}  // namespace sm7::app
