#include "app/rig/trial_pool.hpp"

#include <memory>
#include <nlohmann/json.hpp>

#include "app/infra/process_pool.hpp"
#include "app/rig/trial_wire.hpp"

namespace sm7::app {
namespace {

// A worker's simulated cell: one at a time, made the next scenario's in place when its tasks move on
// to one of the same scene structure (Cell::take: the paper's conditions of one region), else
// rebuilt (tasks come grouped by scenario). Each worker process (a fork) has its own copy.
class CellCache {
 public:
  CellCache(const std::vector<Scenario>& scenarios, const RunOptions& options)
      : scenarios_(scenarios), options_(options) {}
  Cell& of(int scenario) {
    if (scenario != scenario_) {
      cell_for(cell_, scenarios_.at(scenario), options_);
      scenario_ = scenario;
    }
    return *cell_;
  }

 private:
  const std::vector<Scenario>& scenarios_;
  RunOptions options_;
  std::unique_ptr<Cell> cell_;
  int scenario_ = -1;
};

}  // namespace

void run_trial_tasks_each(const std::vector<Scenario>& scenarios,
                          const std::vector<TrialTask>& tasks, int jobs,
                          const TrialResultDone& on_result, const RunOptions& options) {
  CellCache cells(scenarios, options);
  run_process_pool(
      static_cast<int>(tasks.size()), jobs,
      [&](int i) {
        const TrialTask& t = tasks[i];
        // One line of text, exact: the same path for every `jobs`, so the numbers cannot differ.
        return to_wire(run_trial(cells.of(t.scenario), t.trial));
      },
      [&](int i, const std::string& line) { on_result(i, from_wire(line)); });
}

std::vector<TrialResult> run_trial_tasks(const std::vector<Scenario>& scenarios,
                                         const std::vector<TrialTask>& tasks, int jobs,
                                         const TrialDone& on_done, const RunOptions& options) {
  std::vector<TrialResult> results(tasks.size());
  int done = 0;
  run_trial_tasks_each(
      scenarios, tasks, jobs,
      [&](int i, TrialResult result) {
        results.at(i) = std::move(result);
        if (on_done) on_done(++done, tasks[i]);
      },
      options);
  return results;
}

std::vector<std::vector<TrialResult>> run_method_tasks(
    const std::vector<Scenario>& scenarios, const std::vector<TrialTask>& tasks,
    const std::vector<controller::MethodChoice>& methods, int jobs, const TrialDone& on_done,
    const RunOptions& options) {
  std::vector<std::vector<TrialResult>> results(tasks.size());
  int done = 0;
  CellCache cells(scenarios, options);
  run_process_pool(
      static_cast<int>(tasks.size()), jobs,
      [&](int i) {
        const TrialTask& t = tasks[i];
        // One line: a JSON array of the methods' wire lines, each exact.
        nlohmann::json lines = nlohmann::json::array();
        for (const TrialResult& r : run_trial_methods(cells.of(t.scenario), t.trial, methods)) {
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
