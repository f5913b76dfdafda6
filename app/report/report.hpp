#pragma once
// What `run` writes, and `paper` for each condition: result.json, steps.csv and the data of the
// pixel-track figure, all from the typed trial results (docs/scenarios.md lists the fields).
#include <string>
#include <vector>

#include "app/infra/json_util.hpp"
#include "app/infra/staged_output.hpp"
#include "app/infra/stats.hpp"
#include "app/rig/trial_result.hpp"
#include "app/scenario/scenario.hpp"

namespace sm7::app {

// Over trials: placement errors (9) and Euclidean, fit errors (8), how many trials placed.
struct TrialsSummary {
  int trials = 0, placed = 0;
  Stats placement_rms_mm, placement_euclid_mm, fit_rms_px;  // (9), Euclidean, (8)
};
TrialsSummary summarize_trials(const std::vector<TrialResult>& trials);
Json to_json(const TrialsSummary& s);

// What a command writes on stderr of the trials whose method failed (status method_failed): one
// line per distinct message with how many trials had it, in the order first seen; "" when none.
std::string method_failures_text(const std::vector<TrialResult>& trials);

// How a run's target pixels were taken, for every file that reports a run (result.json,
// compare.json, a sweep's points and summary): {"target_pixels": "observed" or "projection",
// "target_pixels_ideal": false or true}; true: the simulator's projection of the target (ground
// truth plus noise) was the controller's input instead of a detection.
Json target_pixels_json(TargetPixels p);

// One trial as result.json holds it (without its per-step records).
Json trial_json(const TrialResult& t);

// result.json: the scenario, every trial and the summary.
Json result_document(const Scenario& scenario, const std::vector<TrialResult>& trials);

// steps.csv: one row per trial, step and camera.
std::string steps_csv(const std::vector<TrialResult>& trials);

// Writes result.json, steps.csv and the data of the first trial's pixel-track figure
// (tracks_data.csv) under `prefix` in out ("" or "A_type_3/"). Returns the names of the figure data
// written (relative to out.dir()), to be drawn once the output is committed (figures.hpp).
std::vector<std::string> write_run_outputs(StagedOutput& out, const std::string& prefix,
                                           const Scenario& scenario,
                                           const std::vector<TrialResult>& trials);

}  // namespace sm7::app
