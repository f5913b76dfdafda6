#include "app/cli/cmd_compare.hpp"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <unordered_set>

#include "app/infra/errors.hpp"
#include "app/infra/format.hpp"
#include "app/infra/progress.hpp"
#include "app/infra/provenance.hpp"
#include "app/infra/staged_output.hpp"
#include "app/report/compare_report.hpp"
#include "app/report/figures.hpp"
#include "app/report/report.hpp"
#include "app/rig/trial_pool.hpp"
#include "app/scenario/paper_conditions.hpp"
#include "app/scenario/scenario.hpp"

namespace sm7::app {
namespace {

// "refine:rounds=3,weight=10,paper" -> "refine:rounds=3,weight=10", "paper": an item with '=' and
// no ':' continues the method before it.
std::vector<controller::MethodChoice> parse_methods(const std::string& text, const Scenario& s) {
  std::vector<std::string> items;
  std::string item;
  std::istringstream in(text);
  while (std::getline(in, item, ',')) {
    const bool continues = item.find('=') != std::string::npos &&
                           item.find(':') == std::string::npos && !items.empty();
    if (continues) {
      items.back() += "," + item;
    } else {
      items.push_back(item);
    }
  }
  if (items.empty()) throw UserError("--methods: expected a list of methods, got ''");
  std::vector<controller::MethodChoice> methods;
  std::unordered_set<std::string> seen;  // the methods' texts: one look-up per item
  for (const auto& m : items) {
    methods.push_back(parse_method_option("--methods", m, s));
    if (!seen.insert(methods.back().text()).second)
      throw UserError("--methods: " + m + " is given twice");
  }
  return methods;
}

}  // namespace

int run_compare(const std::string& out_dir, const CompareOptions& options) {
  claim_output_dir(out_dir, "compare", options.force,
                   {options.paper ? default_paper_scenario() : options.scenario});
  const auto start = std::chrono::steady_clock::now();
  Scenario base = load_scenario(options.paper ? default_paper_scenario() : options.scenario);
  if (options.seed) base.seed = *options.seed;
  const std::vector<controller::MethodChoice> methods = parse_methods(options.methods, base);
  add_provenance_seed("scenario", base.seed);

  CompareInput in;
  in.trials = options.trials;
  for (const auto& m : methods) in.methods.push_back(m.text());
  const std::vector<Scenario> scenarios = compare_conditions(base, options.paper, in);

  std::vector<TrialTask> tasks;
  for (int s = 0; s < static_cast<int>(scenarios.size()); ++s)
    for (int t = 0; t < options.trials; ++t) tasks.push_back({s, t});
  Progress progress("compare", static_cast<int>(tasks.size()));
  const auto results = run_method_tasks(
      scenarios, tasks, methods, options.jobs,
      [&](int done, const TrialTask& t) {
        progress.update(done, in.conditions[t.scenario].name + " trial " + std::to_string(t.trial));
      },
      RunOptions{options.full_frames});
  progress.finish();
  in.results.assign(scenarios.size(), {});
  std::vector<TrialResult> failed;  // the trials whose method failed, for stderr
  for (size_t i = 0; i < tasks.size(); ++i) {
    in.results[tasks[i].scenario].push_back(results[i]);
    for (const TrialResult& r : results[i])
      if (r.status == controller::LoopStatus::kMethodFailed) failed.push_back(r);
  }
  std::cerr << method_failures_text(failed);

  const CompareReport report = write_compare_folder(out_dir, in, options.figure_formats);
  // The whole time: the trials, the files and the figures.
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::cout << report.table << "results in " << out_dir << " (" << fixed(seconds, 1)
            << " s, figures included)\n";
  return report.all_placed ? 0 : 1;
}

}  // namespace sm7::app
