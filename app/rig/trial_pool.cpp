#include "app/rig/trial_pool.hpp"

#include <cstddef>
#include <functional>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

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

// Whether every method is built in (controller::kBuiltInSource).
bool all_built_in(const std::vector<controller::MethodChoice>& methods) {
  for (const controller::MethodChoice& m : methods) {
    const controller::MethodSpec* spec = controller::find_method(m.name);
    if (!spec || spec->source != controller::kBuiltInSource) return false;
  }
  return true;
}

using MethodsOf = std::function<std::vector<controller::MethodChoice>(const TrialTask&)>;
using MethodResults = std::function<void(int task, std::vector<TrialResult> results)>;

// Every task's methods (methods_of) on the same observations of its trial (run_trial_methods),
// results[method] handed to on_result(task, results) as each task's arrive. Built-in methods
// alone and jobs == 1: in the calling process. Otherwise in workers, each noting which method it
// is running: a worker that dies in a method gives that method a failed trial (method_crashed),
// and its replacement runs the task again without it (the others' results do not depend on it);
// one that dies elsewhere fails the command, as a bug of the testbed.
void run_tasks(const std::vector<Scenario>& scenarios, const std::vector<TrialTask>& tasks,
               int jobs, const MethodsOf& methods_of, const RunOptions& options,
               const MethodResults& on_result) {
  CellCache cells(scenarios, options);
  // Per task, the failed trials of the methods that crashed, by their index among its methods: a
  // replacement worker (forked after on_death) runs the task without them.
  std::map<int, std::map<std::size_t, TrialResult>> crashed;
  const auto failed = [&](int task) {
    const auto f = crashed.find(task);
    return f == crashed.end() ? std::map<std::size_t, TrialResult>() : f->second;
  };
  PoolOptions pool;
  for (const TrialTask& t : tasks) pool.isolate = pool.isolate || !all_built_in(methods_of(t));
  pool.on_death = [&](const PoolDeath& death) {
    const TrialTask& t = tasks.at(static_cast<std::size_t>(death.task));
    const std::vector<controller::MethodChoice> methods = methods_of(t);
    std::size_t m = 0;
    try {
      m = std::stoul(death.note);
    } catch (const std::exception&) {
      return AfterDeath::kFail;  // not in a method
    }
    std::map<std::size_t, TrialResult>& out = crashed[death.task];
    if (m >= methods.size() || out.count(m)) return AfterDeath::kFail;
    out[m] = method_failed_trial(scenarios.at(t.scenario), t.trial, methods[m],
                                 method_crashed(methods[m], death_text(death)));
    if (out.size() < methods.size()) return AfterDeath::kRetry;
    std::vector<TrialResult> results;
    for (auto& [index, r] : out) results.push_back(std::move(r));
    on_result(death.task, std::move(results));
    return AfterDeath::kSkip;
  };
  run_process_pool(
      static_cast<int>(tasks.size()), jobs,
      [&](int i, const PoolNote& note) {
        const TrialTask& t = tasks[i];
        const std::vector<controller::MethodChoice> all = methods_of(t);
        const std::map<std::size_t, TrialResult> skip = failed(i);
        std::vector<controller::MethodChoice> methods;
        std::vector<std::size_t> index;  // of methods[k] among all
        for (std::size_t m = 0; m < all.size(); ++m) {
          if (!skip.count(m)) methods.push_back(all[m]), index.push_back(m);
        }
        // One line, exact: a JSON array of the methods' wire lines, the same path for every `jobs`,
        // so the numbers cannot differ.
        nlohmann::json lines = nlohmann::json::array();
        for (const TrialResult& r :
             run_trial_methods(cells.of(t.scenario), t.trial, methods, nullptr, nullptr,
                               [&](std::size_t k) { note(std::to_string(index[k])); })) {
          lines.push_back(to_wire(r));
        }
        note("");  // out of the methods
        return lines.dump();
      },
      [&](int i, const std::string& line) {
        std::map<std::size_t, TrialResult> skip = failed(i);
        const nlohmann::json lines = nlohmann::json::parse(line);
        std::vector<TrialResult> results;
        auto next = lines.begin();
        for (std::size_t m = 0; m < lines.size() + skip.size(); ++m) {
          if (skip.count(m)) {
            results.push_back(std::move(skip[m]));
          } else {
            results.push_back(from_wire((next++)->get<std::string>()));
          }
        }
        on_result(i, std::move(results));
      },
      pool);
}

}  // namespace

void run_trial_tasks_each(const std::vector<Scenario>& scenarios,
                          const std::vector<TrialTask>& tasks, int jobs,
                          const TrialResultDone& on_result, const RunOptions& options) {
  run_tasks(
      scenarios, tasks, jobs,
      [&](const TrialTask& t) {
        return std::vector<controller::MethodChoice>{scenarios.at(t.scenario).method};
      },
      options,
      [&](int i, std::vector<TrialResult> results) { on_result(i, std::move(results.at(0))); });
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
  run_tasks(
      scenarios, tasks, jobs, [&](const TrialTask&) { return methods; }, options,
      [&](int i, std::vector<TrialResult> r) {
        results.at(i) = std::move(r);
        if (on_done) on_done(++done, tasks[i]);
      });
  return results;
}

}  // namespace sm7::app
