#pragma once
// Runs trials in parallel on one machine: `jobs` worker processes, each with its own MuJoCo world and
// OSMesa context (one llvmpipe rasterizer is shared by every context in a process, so threads would
// serialise on it; processes do not). Trial k always has the same seed, whichever worker runs it, and
// results come back in task order (through app/rig/trial_wire.hpp), so the output is identical for every `jobs`.
// jobs == 1 runs in the calling process when every method is built in (controller::kBuiltInSource),
// else in one worker. A method that throws fails its own trial (run_trial_methods); one that crashes
// its worker too (controller::LoopStatus::kMethodFailed, app/rig/trial.hpp's wording), and the
// worker's replacement runs the task's other methods again without it, which gives their same
// numbers (docs/methods.md#when-a-method-fails).
//
// Across machines, run independent shards on an existing engine (Slurm array, GNU parallel): see
// docs/performance.md; nothing here schedules work across machines.
#include <functional>
#include <vector>

#include "app/rig/run_options.hpp"
#include "app/rig/trial.hpp"
#include "app/scenario/scenario.hpp"

namespace sm7::app {

struct TrialTask {
  int scenario = 0;  // index into the scenarios given
  int trial = 0;
};

using TrialDone = std::function<void(int done, const TrialTask& task)>;

// Every task run with `options` (app/rig/run_options.hpp).
std::vector<TrialResult> run_trial_tasks(const std::vector<Scenario>& scenarios,
                                         const std::vector<TrialTask>& tasks, int jobs,
                                         const TrialDone& on_done = {},
                                         const RunOptions& options = {});

// The same, each result handed to on_result(task index, result) in the parent as it arrives (a
// sweep stores a point as soon as its trials are in); the results are those of run_trial_tasks.
using TrialResultDone = std::function<void(int task, TrialResult result)>;
void run_trial_tasks_each(const std::vector<Scenario>& scenarios,
                          const std::vector<TrialTask>& tasks, int jobs,
                          const TrialResultDone& on_result, const RunOptions& options = {});

// Every method on the same observations of each task's trial (run_trial_methods):
// results[task][method], the same for every `jobs`.
std::vector<std::vector<TrialResult>> run_method_tasks(
    const std::vector<Scenario>& scenarios, const std::vector<TrialTask>& tasks,
    const std::vector<controller::MethodChoice>& methods, int jobs, const TrialDone& on_done = {},
    const RunOptions& options = {});

}  // namespace sm7::app
