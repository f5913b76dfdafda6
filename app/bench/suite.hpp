#pragma once
// `sm7sim bench -o DIR [--baseline FILE] [--update-baseline]`: the scenario benchmark that gates
// algorithm changes in CI (measurement: measure.hpp; gate: gate.hpp). A fixed suite
// (bench_suite()) runs in this process, one trial after the other, and DIR/bench.json gets per
// condition the placement error (9), the fit error (8), the detector's centre error against ground
// truth, frames per second and where the time went.
//
// Against a baseline (committed: bench/baseline.json for paper, bench/baseline_<method>.json for
// the others) of the same suite (conditions, method, trials, seed; else exit 2 before measuring,
// gate.hpp) it prints old, new and change and fails (exit 1) when accuracy regresses beyond
// kAccuracyRelTol / kAccuracyAbsTol, or when a condition's time per trial, as a ratio to a
// reference workload timed in the same run, grew by more than kTimeRatioFactor. --update-baseline
// writes this run as the new baseline instead. A trial whose method failed (docs/methods.md) fails
// the run (exit 1) whatever the baseline, and is never written as one; a method not built in runs
// in a worker process, so that its crash fails only the condition it ran.
#include <string>
#include <vector>

namespace sm7::bench {

struct BenchOptions {
  std::string out_dir;
  std::string baseline;  // empty: no comparison
  bool update_baseline = false;
  bool force = false;  // replace a folder that is not bench's output
  int trials = 3;                       // per condition; part of the suite (a baseline must match)
  std::vector<std::string> conditions;  // a subset of the suite's conditions; empty = all
  std::string method;  // --method NAME[:key=value,...]; empty: paper (the suite of the baseline)
  bool full_frames = false;  // --full-frames: whole images, no kept frames (app::RunOptions)
};

int run_bench(const BenchOptions& options);

}  // namespace sm7::bench
