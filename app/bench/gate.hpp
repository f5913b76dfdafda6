#pragma once
// The scenario benchmark's gate: a run's measurements (app/bench/measure.hpp) against a baseline
// (bench/baseline.json is the committed one). Prints old, new and change per metric and counts the
// failures: accuracy that regressed beyond kAccuracyRelTol / kAccuracyAbsTol, counts that dropped,
// or a condition's time per trial, as a ratio to the reference workload timed in the same run, that
// grew by more than kTimeRatioFactor.
#include <string>

#include "app/infra/json_util.hpp"

namespace sm7::bench {

using app::Json;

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

// The baseline file (UserError when missing or not JSON).
Json load_baseline(const std::string& path);

// Compares a run (new_doc) with a baseline (old_doc, read from baseline_path); prints the table to
// stdout, fills `comparison` (what bench.json records) and returns the number of failed checks.
// UserError when the two are not runs of the same suite.
int compare(const Json& old_doc, const Json& new_doc, const std::string& baseline_path,
            Json& comparison);

}  // namespace sm7::bench
