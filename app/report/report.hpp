#pragma once
// What `run` and `paper` write: result.json, steps.csv and the figures, all from trial JSON.
#include <string>
#include <vector>

#include "app/scenario/scenario.hpp"
#include "app/infra/staged_output.hpp"
#include "app/rig/trial.hpp"

namespace sm7::app {

struct Stats {
  int n = 0;
  double mean = 0.0, std = 0.0, min = 0.0, max = 0.0;  // std: sample standard deviation (n − 1)
};
Stats stats_of(const std::vector<double>& values);
Json to_json(const Stats& s);

// Over trials: placement errors (9) and Euclidean, fit errors (8), how many trials placed.
Json summarize_trials(const std::vector<Json>& trials);

// result.json: the scenario, every trial (without its per-step records) and the summary.
Json result_document(const Scenario& scenario, const std::vector<Json>& trials);

// steps.csv: one row per trial, step and camera.
std::string steps_csv(const std::vector<Json>& trials);

// Writes result.json, steps.csv and the pixel-track figure of the first trial (tracks.png) under
// `prefix` in out ("" or "A_type_3/").
void write_run_outputs(StagedOutput& out, const std::string& prefix, const Scenario& scenario,
                       const std::vector<Json>& trials);

}  // namespace sm7::app
