#pragma once
// One trial of a scenario: a fresh start of the simulated cell, the vision control loop closed on it,
// and everything measured, as JSON (the one form in which trial results travel between worker
// processes and into reports, so `--jobs` cannot change a number).
#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>

#include "app/scenario/scenario.hpp"
#include "app/infra/stage_times.hpp"
#include "sim/renderer.hpp"
#include "sim/world.hpp"

namespace sm7::app {

using Json = nlohmann::ordered_json;

// A scenario's simulated cell, built once and reset for every trial.
class Cell {
 public:
  explicit Cell(const Scenario& scenario);
  const Scenario& scenario() const { return scenario_; }
  sim::World& world() { return *world_; }
  sim::Renderer& renderer() { return *renderer_; }

 private:
  const Scenario& scenario_;
  std::unique_ptr<sim::World> world_;
  std::unique_ptr<sim::Renderer> renderer_;
};

// The seed of trial k of a scenario.
std::uint64_t trial_seed(const Scenario& scenario, int trial);

// Runs trial `trial` (0-based) in `cell`. See README for the fields. With `times`, adds where the
// trial's wall time went (nothing of it enters the JSON, which stays deterministic).
Json run_trial(Cell& cell, int trial, StageTimes* times = nullptr);

}  // namespace sm7::app
