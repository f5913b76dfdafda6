#include "app/rig/trial_pool.hpp"

#include <memory>
#include <nlohmann/json.hpp>

#include "app/infra/process_pool.hpp"
#include "app/rig/trial_wire.hpp"

namespace sm7::app {

std::vector<TrialResult> run_trial_tasks(const std::vector<Scenario>& scenarios,
                                         const std::vector<TrialTask>& tasks, int jobs,
                                         const TrialDone& on_done) {
  std::vector<TrialResult> results(tasks.size());
  int done = 0;
  // Each worker process (a fork) has its own copy of these: one simulated cell at a time, rebuilt
  // when its tasks move on to the next scenario (tasks come grouped by scenario).
  std::unique_ptr<Cell> cell;
  int cell_scenario = -1;
  run_process_pool(
      static_cast<int>(tasks.size()), jobs,
      [&](int i) {
        const TrialTask& t = tasks[i];
        if (t.scenario != cell_scenario) {
          cell.reset();
          cell = std::make_unique<Cell>(scenarios.at(t.scenario));
          cell_scenario = t.scenario;
        }
        // One line of text, exact: the same path for every `jobs`, so the numbers cannot differ.
        return to_wire(run_trial(*cell, t.trial));
      },
      [&](int i, const std::string& line) {
        results.at(i) = from_wire(line);
        if (on_done) on_done(++done, tasks[i]);
      });
  return results;
}

std::vector<std::vector<TrialResult>> run_method_tasks(
    const std::vector<Scenario>& scenarios, const std::vector<TrialTask>& tasks,
    const std::vector<controller::MethodChoice>& methods, int jobs, const TrialDone& on_done) {
  std::vector<std::vector<TrialResult>> results(tasks.size());
  int done = 0;
  std::unique_ptr<Cell> cell;
  int cell_scenario = -1;
  run_process_pool(
      static_cast<int>(tasks.size()), jobs,
      [&](int i) {
        const TrialTask& t = tasks[i];
        if (t.scenario != cell_scenario) {
          cell.reset();
          cell = std::make_unique<Cell>(scenarios.at(t.scenario));
          cell_scenario = t.scenario;
        }
        // One line: a JSON array of the methods' wire lines, each exact.
        nlohmann::json lines = nlohmann::json::array();
        for (const TrialResult& r : run_trial_methods(*cell, t.trial, methods)) {
          lines.push_back(to_wire(r));
        }
        return lines.dump();
      },
      [&](int i, const std::string& line) {
        for (const auto& l : nlohmann::json::parse(line)) {
          results.at(i).push_back(from_wire(l.get<std::string>()));
        }
        if (on_done) on_done(++done, tasks[i]);
      });
  return results;
}

}  // namespace sm7::app
