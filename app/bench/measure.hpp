#pragma once
// The scenario benchmark's measurement: a fixed suite of the paper's conditions on the default
// scene, each run for a few trials in this process, one after the other; per condition the accuracy
// (placement error (9), fit error (8), the detector's centre error against ground truth, counts)
// and where the time went (the stage timers), plus a reference workload timed in the same run so
// that times compare across machines and loads as ratios.
#include <memory>
#include <string>
#include <vector>

#include "app/infra/json_util.hpp"
#include "app/rig/trial.hpp"
#include "app/scenario/paper_conditions.hpp"

namespace sm7::bench {

using app::Json;

// The suite's condition names (paper conditions of the default scene).
std::vector<std::string> bench_suite();

// Fixed single-threaded work that shares no code with the project; its time in seconds.
double reference_workload_s();
// How many times the reference runs before and after the suite (the median is used).
inline constexpr int kReferenceRepeats = 5;

// One condition's trials: accuracy from the typed trial results, time from the timers. `cell` is the
// suite's simulated cell: made for this condition, or taken over from the previous one when its scene
// has the same structure (app::Cell::take), as a worker of `paper` does.
// A trial whose method failed (app::method_failed_trial) counts as not placed and adds its message
// to "method_failures", a key the condition has only then.
Json measure_condition(const app::PaperCondition& condition, int trials,
                       std::unique_ptr<app::Cell>& cell, const app::RunOptions& options);

// A condition whose worker died in the method (`message`: app::method_crashed): its keys as
// measure_condition writes them, nothing placed, nothing measured (nulls), the message in
// "method_failures".
Json crashed_condition(const app::PaperCondition& condition, int trials,
                       const std::string& message);

}  // namespace sm7::bench
