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

// A scenario's region: the one its obstacle rules all name ('A' or 'B'), else '-' (no obstacle, rules
// by explicit steps, or both regions), which is charted with region A as Fig. 8 shows the
// unobstructed case beside it.
char scenario_region(const Scenario& s) {
  if (s.obstacles.empty() || !s.obstacles.front().region) return '-';
  const char region = *s.obstacles.front().region;
  for (const ObstacleRule& o : s.obstacles)
    if (o.region != region) return '-';
  return region;
}

// Its type: the steps hidden by its one region rule; 0 otherwise.
int scenario_type(const Scenario& s) {
  return scenario_region(s) != '-' && s.obstacles.size() == 1 ? s.obstacles.front().type : 0;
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
  in.scenario = base.file;
  in.seed = base.seed;
  in.target_pixels = base.target_pixels;
  in.trials = options.trials;
  for (const auto& m : methods) in.methods.push_back(m.text());
  std::vector<Scenario> scenarios;
  if (options.paper) {
    const std::vector<PaperCondition> conditions = paper_conditions(base);
    for (const auto& c : conditions) {
      in.conditions.push_back({c.name, c.region, c.type, false});
      scenarios.push_back(c.scenario);
    }
    // Region B once more with the obstacle also hiding the refinement looks.
    for (const auto& c : conditions) {
      if (c.region != 'B') continue;
      Scenario hidden = c.scenario;
      for (auto& o : hidden.obstacles) o.hides_refinement = true;
      in.conditions.push_back({c.name + "_hidden_looks", c.region, c.type, true});
      scenarios.push_back(hidden);
    }
  } else {
    const bool hides = std::any_of(base.obstacles.begin(), base.obstacles.end(),
                                   [](const ObstacleRule& o) { return o.hides_refinement; });
    in.conditions.push_back({base.name, scenario_region(base), scenario_type(base), hides});
    scenarios.push_back(base);
  }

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

  StagedOutput out(out_dir, "compare");
  const CompareReport report = write_compare_outputs(out, in);
  stage_provenance(out);
  out.commit();
  std::vector<std::filesystem::path> data;
  for (const auto& f : report.figure_data) data.push_back(std::filesystem::path(out_dir) / f);
  draw_figures(data, options.figure_formats, out_dir);
  // The whole time: the trials, the files and the figures.
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::cout << report.table << "results in " << out_dir << " (" << fixed(seconds, 1)
            << " s, figures included)\n";
  return report.all_placed ? 0 : 1;
}

}  // namespace sm7::app
