#include "app/cli/cmd_run.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <stdexcept>

#include "app/infra/format.hpp"
#include "app/infra/progress.hpp"
#include "app/infra/provenance.hpp"
#include "app/infra/staged_output.hpp"
#include "app/infra/stats.hpp"
#include "app/report/figures.hpp"
#include "app/report/paper_report.hpp"
#include "app/report/report.hpp"
#include "app/report/run_frames.hpp"
#include "app/rig/trial.hpp"
#include "app/rig/trial_pool.hpp"
#include "app/scenario/paper_conditions.hpp"
#include "app/scenario/scenario.hpp"

namespace sm7::app {
namespace {

std::vector<TrialTask> tasks_for(int scenarios, int trials) {
  std::vector<TrialTask> tasks;
  for (int s = 0; s < scenarios; ++s)
    for (int t = 0; t < trials; ++t) tasks.push_back({s, t});
  return tasks;
}

std::vector<std::filesystem::path> in_folder(const std::string& dir,
                                             const std::vector<std::string>& names) {
  std::vector<std::filesystem::path> paths;
  for (const auto& n : names) paths.push_back(std::filesystem::path(dir) / n);
  return paths;
}

}  // namespace

int run_run(const std::string& scenario_path, const std::string& out_dir,
            const RunCommandOptions& options) {
  claim_output_dir(out_dir, "run", options.force, {scenario_path});
  Scenario scenario = load_scenario(scenario_path);
  if (options.seed) scenario.seed = *options.seed;
  if (!options.method.empty()) {
    scenario.method = parse_method_option("--method", options.method, scenario);
  }
  add_provenance_seed("scenario", scenario.seed);
  const auto start = std::chrono::steady_clock::now();
  Progress progress("run " + scenario.name, options.trials);
  const std::vector<TrialResult> trials = run_trial_tasks(
      {scenario}, tasks_for(1, options.trials), options.jobs,
      [&](int done, const TrialTask& t) {
        progress.update(done, "trial " + std::to_string(t.trial));
      },
      RunOptions{options.full_frames});
  progress.finish();
  std::cerr << method_failures_text(trials);
  write_run_folder(out_dir, scenario, trials, options.frames, options.figure_formats);

  const TrialsSummary summary = summarize_trials(trials);
  const Stats& e = summary.placement_rms_mm;
  std::cout << scenario.name << ": " << summary.placed << "/" << counted(options.trials, "trial")
            << " placed; placement error (9) mean " << fixed(value_or_nan(e, e.mean)) << " mm, std "
            << fixed(value_or_nan(e, e.std)) << ", max " << fixed(value_or_nan(e, e.max))
            << "; results in " << out_dir << " ("
            << fixed(
                   std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(),
                   1)
            << " s)\n";
  return summary.placed == options.trials ? 0 : 1;
}

int run_paper(const std::string& base_scenario_path, const std::string& out_dir,
              const RunCommandOptions& options) {
  claim_output_dir(out_dir, "paper", options.force, {base_scenario_path});
  Scenario base = load_scenario(base_scenario_path);
  if (options.seed) base.seed = *options.seed;
  if (!options.method.empty()) base.method = parse_method_option("--method", options.method, base);
  const std::vector<PaperCondition> conditions = paper_conditions(base);
  add_provenance_seed("scenario", base.seed);
  std::vector<Scenario> scenarios;
  for (const auto& c : conditions) scenarios.push_back(c.scenario);

  const auto start = std::chrono::steady_clock::now();
  const std::vector<TrialTask> tasks =
      tasks_for(static_cast<int>(conditions.size()), options.trials);
  Progress progress("paper", static_cast<int>(tasks.size()));
  const std::vector<TrialResult> results = run_trial_tasks(
      scenarios, tasks, options.jobs,
      [&](int done, const TrialTask& t) {
        progress.update(done, conditions[t.scenario].name + " trial " + std::to_string(t.trial));
      },
      RunOptions{options.full_frames});
  progress.finish();
  std::cerr << method_failures_text(results);

  StagedOutput out(out_dir, "paper");
  const PaperReport report = write_paper_outputs(out, base, conditions, results, options.trials);
  stage_provenance(out);
  out.commit();
  draw_figures(in_folder(out_dir, report.figure_data), options.figure_formats, out_dir);
  // The whole time: the trials, the files and the figures.
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::cout << report.table << "\n"
            << counted(static_cast<long long>(conditions.size()), "condition") << " x "
            << counted(options.trials, "trial") << " in " << fixed(seconds, 1)
            << " s (figures included); results in " << out_dir << "\n";
  return report.all_placed ? 0 : 1;
}

}  // namespace sm7::app
