#pragma once
// The scenario benchmark's gate: a run's measurements (app/bench/measure.hpp) against a baseline
// of the same suite (committed: bench/baseline.json for paper, bench/baseline_<method>.json for
// each other method; a baseline of another suite is refused). Prints old, new and change per
// metric and counts the failures: accuracy that regressed beyond kAccuracyRelTol /
// kAccuracyAbsTol, counts that dropped, or a condition's time per trial, as a ratio to the
// reference workload timed in the same run, that grew by more than kTimeRatioFactor.
#include <string>

#include "app/infra/json_util.hpp"

namespace sm7::bench {

using app::Json;

// Accuracy gate: a metric where larger is worse (placement, fit and detector error; the mean and
// the max over a condition's trials) fails when new > old + kAccuracyAbsTol + kAccuracyRelTol *
// |old|. The allowance is 0.0005 + 0.5 % of the baseline's value: 0.0010 mm at 0.1 mm (flattened's
// placement), 0.0032 mm at 0.54 mm (paper, no obstacle), 0.0056 mm at 1.02 mm (paper, region B
// type 3). Why one at all: the results are deterministic for a build (same seeds, same images), so
// on one machine any change is real; the allowance is for floating-point differences between
// compilers, CPUs and Mesa versions, which scale with the value (their size is not measured: one
// machine runs the suite).
// What it detects: a change that worsens a condition's mean or max by more than the allowance. It
// is not a test against the noise: a change that worsens one trial of n by d moves the mean by
// d / n (the max by up to d), so the mean fails only when d > n x allowance: with the suite's 3
// trials, d > 0.010 mm for paper without obstacles (where its trials spread over 0.524-0.544 mm)
// and d > 0.017 mm in region B type 3, d > 0.003 mm for flattened; with the 1-trial reduced suites
// of the other methods, d > the allowance at that trial's value (0.00054 mm for refine's 0.0088 mm
// in region B type 3, 0.0056 mm for changepoint's 1.01 mm there).
// What it cannot detect: a worsening below that (it grows with the value: a method placing at 5 mm
// is allowed 0.0255 mm); an improvement (reported "better", never a failure); anything outside the
// suite (other conditions, scenes, parameters); a change that moves trials but neither the mean
// nor the max beyond the allowance. Counts (trials placed, detections) must not drop at all.
inline constexpr double kAccuracyRelTol = 0.005;
inline constexpr double kAccuracyAbsTol = 0.0005;  // mm or px
// Timing gate: (seconds per trial) / (reference workload seconds), new over old, above this fails.
// Wide because CI machines are shared: on this 2-core machine with another job running the ratio
// moved by up to ~1.6x between runs of the same build (llvmpipe renders with every core, the
// reference uses one).
inline constexpr double kTimeRatioFactor = 3.0;

// The baseline file (UserError when missing or not JSON).
Json load_baseline(const std::string& path);

// UserError (naming baseline_path and what differs) unless the run's suite (new_doc["suite"]: its
// conditions, method, trials per condition, seed and scenario) is the baseline's: a gate compares
// like with like, and a run of part of the suite passes nothing.
void check_same_suite(const Json& old_doc, const Json& new_doc, const std::string& baseline_path);

// Compares a run (new_doc) with a baseline (old_doc, read from baseline_path); prints the table to
// stdout, fills `comparison` (what bench.json records) and returns the number of failed checks.
// UserError when the two are not runs of the same suite (check_same_suite, and every condition the
// baseline measured measured here with as many trials).
int compare(const Json& old_doc, const Json& new_doc, const std::string& baseline_path,
            Json& comparison);

}  // namespace sm7::bench
