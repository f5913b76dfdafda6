#include "app/cli/cmd_run.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>

#include "app/report/figures.hpp"
#include "app/scenario/paper_conditions.hpp"
#include "app/infra/progress.hpp"
#include "app/report/report.hpp"
#include "app/scenario/scenario.hpp"
#include "app/infra/staged_output.hpp"
#include "app/rig/trial_pool.hpp"

namespace sm7::app {
namespace {

std::vector<TrialTask> tasks_for(int scenarios, int trials) {
  std::vector<TrialTask> tasks;
  for (int s = 0; s < scenarios; ++s)
    for (int t = 0; t < trials; ++t) tasks.push_back({s, t});
  return tasks;
}

std::string fixed(double v, int decimals = 3) {
  if (!std::isfinite(v)) return "-";
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.*f", decimals, v);
  return buffer;
}

double number_or_nan(const Json& v) {
  return v.is_null() ? std::nan("") : v.get<double>();
}

}  // namespace

int run_run(const std::string& scenario_path, const std::string& out_dir,
            const RunOptions& options) {
  Scenario scenario = load_scenario(scenario_path);
  if (options.seed) scenario.seed = *options.seed;
  const auto start = std::chrono::steady_clock::now();
  Progress progress("run " + scenario.name, options.trials);
  const std::vector<Json> trials = run_trial_tasks(
      {scenario}, tasks_for(1, options.trials), options.jobs, [&](int done, const TrialTask& t) {
        progress.update(done, "trial " + std::to_string(t.trial));
      });
  progress.finish();
  StagedOutput out(out_dir);
  write_run_outputs(out, "", scenario, trials);
  out.commit();

  const Json summary = summarize_trials(trials);
  const Json& e = summary["placement_error_rms_mm"];
  std::cout << scenario.name << ": " << summary["trials_placed"].get<int>() << "/" << options.trials
            << " trials placed; placement error (9) mean " << fixed(number_or_nan(e["mean"]))
            << " mm, std " << fixed(number_or_nan(e["std"])) << ", max "
            << fixed(number_or_nan(e["max"])) << "; results in " << out_dir << " ("
            << fixed(
                   std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(),
                   1)
            << " s)\n";
  return summary["trials_placed"].get<int>() == options.trials ? 0 : 1;
}

int run_paper(const std::string& base_scenario_path, const std::string& out_dir,
              const RunOptions& options) {
  Scenario base = load_scenario(base_scenario_path);
  if (options.seed) base.seed = *options.seed;
  const std::vector<PaperCondition> conditions = paper_conditions(base);
  std::vector<Scenario> scenarios;
  for (const auto& c : conditions) scenarios.push_back(c.scenario);

  const auto start = std::chrono::steady_clock::now();
  const std::vector<TrialTask> tasks =
      tasks_for(static_cast<int>(conditions.size()), options.trials);
  Progress progress("paper", static_cast<int>(tasks.size()));
  const std::vector<Json> results =
      run_trial_tasks(scenarios, tasks, options.jobs, [&](int done, const TrialTask& t) {
        progress.update(done, conditions[t.scenario].name + " trial " + std::to_string(t.trial));
      });
  progress.finish();
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  StagedOutput out(out_dir);
  Json summary;
  summary["scenario"] = base.file;
  summary["seed"] = base.seed;
  summary["trials_per_condition"] = options.trials;
  summary["conditions"] = Json::array();
  std::ostringstream csv;
  csv << "condition,region,type,trials_placed,placement_error_mean_mm,placement_error_std_mm,"
         "placement_error_min_mm,placement_error_max_mm,placement_error_euclidean_mean_mm,fit_"
         "error_min_px,"
         "fit_error_max_px,paper_placement_error_mm,paper_fit_error_px\n";
  std::vector<BarEntry> bars_a, bars_b;
  std::ostringstream table;
  table << "condition     placed | placement error (9), mm:  mean    std    min    max | paper     "
           "     "
           "| fit error (8), px: min - max | paper\n";
  bool all_placed = true;
  for (std::size_t c = 0; c < conditions.size(); ++c) {
    const PaperCondition& cond = conditions[c];
    const std::vector<Json> trials(results.begin() + static_cast<long>(c * options.trials),
                                   results.begin() + static_cast<long>((c + 1) * options.trials));
    write_run_outputs(out, cond.name + "/", cond.scenario, trials);
    const Json s = summarize_trials(trials);
    const Json& e = s["placement_error_rms_mm"];
    const Json& f = s["fit_rms_px"];
    all_placed = all_placed && s["trials_placed"].get<int>() == options.trials;
    Json row;
    row["condition"] = cond.name;
    row["region"] = std::string(1, cond.region);
    row["type"] = cond.type;
    row["summary"] = s;
    row["paper_placement_error_mm"] =
        std::isfinite(cond.paper_placement_mm) ? Json(cond.paper_placement_mm) : Json(nullptr);
    row["paper_placement_error_text"] = cond.paper_placement_text;
    row["paper_fit_error_px"] = cond.paper_fit_text;
    summary["conditions"].push_back(row);
    csv << cond.name << ',' << cond.region << ',' << cond.type << ','
        << s["trials_placed"].get<int>() << ',' << fixed(number_or_nan(e["mean"]), 6) << ','
        << fixed(number_or_nan(e["std"]), 6) << ',' << fixed(number_or_nan(e["min"]), 6) << ','
        << fixed(number_or_nan(e["max"]), 6) << ','
        << fixed(number_or_nan(s["placement_error_mm"]["mean"]), 6) << ','
        << fixed(number_or_nan(f["min"]), 6) << ',' << fixed(number_or_nan(f["max"]), 6) << ','
        << (std::isfinite(cond.paper_placement_mm) ? fixed(cond.paper_placement_mm) : "") << ",\""
        << cond.paper_fit_text << "\"\n";
    char line[256];
    std::snprintf(line, sizeof(line),
                  "%-13s %3d/%-3d| %30s %6s %6s %6s | %-14s | %18s - %-7s | %s\n",
                  cond.name.c_str(), s["trials_placed"].get<int>(), options.trials,
                  fixed(number_or_nan(e["mean"])).c_str(), fixed(number_or_nan(e["std"])).c_str(),
                  fixed(number_or_nan(e["min"])).c_str(), fixed(number_or_nan(e["max"])).c_str(),
                  (std::isfinite(cond.paper_placement_mm) ? fixed(cond.paper_placement_mm)
                                                          : std::string("0.504-0.577"))
                      .c_str(),
                  fixed(number_or_nan(f["min"])).c_str(), fixed(number_or_nan(f["max"])).c_str(),
                  cond.paper_fit_text.c_str());
    table << line;
    const BarEntry bar{cond.region == '-' ? "none" : std::to_string(cond.type),
                       number_or_nan(e["mean"]), number_or_nan(e["std"]), cond.paper_placement_mm};
    if (cond.region != 'B') bars_a.push_back(bar);
    if (cond.region != 'A') bars_b.push_back(bar);
  }
  out.write_text("summary.json", summary.dump(2) + "\n");
  out.write_text("summary.csv", csv.str());
  out.write_bytes(
      "fig8_region_A.png",
      placement_bars_png("Region A (middle of the trajectory): placement error by obstacle type "
                         "(paper: 0.504-0.577 mm over all types)",
                         bars_a));
  out.write_bytes(
      "fig9_region_B.png",
      placement_bars_png("Region B (near the target): placement error by obstacle type", bars_b));
  out.commit();
  std::cout << table.str() << "\n"
            << conditions.size() << " conditions x " << options.trials << " trials in "
            << fixed(seconds, 1) << " s; results in " << out_dir << "\n";
  return all_placed ? 0 : 1;
}

}  // namespace sm7::app
