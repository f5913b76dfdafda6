#include "app/report/compare_report.hpp"

#include <algorithm>
#include <filesystem>
#include <map>
#include <sstream>

#include "app/infra/format.hpp"
#include "app/infra/json_util.hpp"
#include "app/infra/provenance.hpp"
#include "app/infra/stats.hpp"
#include "app/report/figures.hpp"
#include "app/report/report.hpp"
#include "app/scenario/paper_conditions.hpp"

namespace sm7::app {
namespace {

struct MethodSummary {
  int trials = 0, placed = 0;
  Stats e9, euclid, fit, extra_moves, extra_frames, wall_s;
  std::map<std::string, int> statuses;  // loop status (and the estimator's) -> trials
};

MethodSummary summarize(const std::vector<std::vector<TrialResult>>& trials, size_t method) {
  MethodSummary s;
  std::vector<double> e9, euclid, fit, moves, frames, wall;
  for (const auto& per_method : trials) {
    const TrialResult& t = per_method.at(method);
    ++s.trials;
    std::string status = controller::to_string(t.status);
    if (t.final_estimate && t.status != controller::LoopStatus::kPlaced) {
      status += std::string(": ") + controller::to_string(t.final_estimate->status);
    }
    ++s.statuses[status];
    if (t.placement) {
      ++s.placed;
      e9.push_back(t.placement->error_rms_mm);
      euclid.push_back(t.placement->error_euclid_mm);
    }
    for (const TrialCamera& c : t.cameras)
      if (c.fit_rms_px) fit.push_back(*c.fit_rms_px);
    // A trial the method failed has no moves, frames or time of its own to count (not zeros).
    if (t.status == controller::LoopStatus::kMethodFailed) continue;
    moves.push_back(t.extra_moves);
    frames.push_back(t.extra_frames);
    wall.push_back(t.method_wall_s);
  }
  s.e9 = stats_of(e9);
  s.euclid = stats_of(euclid);
  s.fit = stats_of(fit);
  s.extra_moves = stats_of(moves);
  s.extra_frames = stats_of(frames);
  s.wall_s = stats_of(wall);
  return s;
}

std::string csv_stats(const Stats& s) {
  auto f = [&](double v) { return s.n ? exact(v) : std::string(); };
  return f(s.mean) + "," + f(s.std) + "," + f(s.min) + "," + f(s.max);
}

std::string region_text(const CompareCondition& c) {
  return c.region == '-' ? std::string("none") : std::string(1, c.region);
}

}  // namespace

CompareReport compare_report(const CompareInput& in) {
  CompareReport report;
  Json doc;
  doc["scenario"] = in.scenario;
  doc["seed"] = in.seed;
  doc.update(target_pixels_json(in.target_pixels));
  doc["trials"] = in.trials;
  doc["methods"] = in.methods;
  doc["conditions"] = Json::array();
  Json timing;
  timing["what"] =
      "wall time of each method's own work per trial (its estimates, refinement moves and looks, "
      "the final move), s; it depends on the machine and its load";
  timing["conditions"] = Json::array();
  std::ostringstream csv, table, fig_a, fig_b;
  csv << "condition,region,type,hides_refinement,method,trials,trials_placed,"
         "placement_error_rms_mean_mm,placement_error_rms_std_mm,placement_error_rms_min_mm,"
         "placement_error_rms_max_mm,placement_error_euclid_mean_mm,placement_error_euclid_std_mm,"
         "placement_error_euclid_min_mm,placement_error_euclid_max_mm,fit_rms_mean_px,fit_rms_std_"
         "px,"
         "fit_rms_min_px,fit_rms_max_px,extra_moves_mean,extra_frames_mean\n";
  const std::string fig_header =
      "condition,method,trials,trials_placed,placement_error_rms_mean_mm,placement_error_rms_std_"
      "mm\n";
  fig_a << fig_header;
  fig_b << fig_header;
  table << "condition                       method                   placed   (9) mean ± std, mm"
           "   extra moves/frames\n";
  for (size_t c = 0; c < in.conditions.size(); ++c) {
    const CompareCondition& cond = in.conditions[c];
    Json jc;
    jc["condition"] = cond.name;
    jc["region"] = region_text(cond);
    jc["type"] = cond.type;
    jc["hides_refinement"] = cond.hides_refinement;
    jc["methods"] = Json::array();
    Json tc;
    tc["condition"] = cond.name;
    tc["methods"] = Json::array();
    for (size_t m = 0; m < in.methods.size(); ++m) {
      const MethodSummary s = summarize(in.results.at(c), m);
      report.all_placed = report.all_placed && s.placed == s.trials;
      Json jm;
      jm["method"] = in.methods[m];
      jm["trials"] = s.trials;
      jm["trials_placed"] = s.placed;
      jm["placement_error_rms_mm"] = to_json(s.e9);
      jm["placement_error_euclid_mm"] = to_json(s.euclid);
      jm["fit_rms_px"] = to_json(s.fit);
      // null when every trial failed (no moves of the method's to count)
      jm["extra_moves_per_trial"] = Json(value_or_nan(s.extra_moves, s.extra_moves.mean));
      jm["extra_frames_per_trial"] = Json(value_or_nan(s.extra_frames, s.extra_frames.mean));
      Json statuses;
      for (const auto& [k, n] : s.statuses) statuses[k] = n;
      jm["statuses"] = statuses;
      jc["methods"].push_back(jm);
      tc["methods"].push_back({{"method", in.methods[m]},
                               {"wall_mean_s", value_or_nan(s.wall_s, s.wall_s.mean)},
                               {"wall_max_s", value_or_nan(s.wall_s, s.wall_s.max)},
                               {"wall_total_s", s.wall_s.mean * s.wall_s.n}});
      csv << csv_field(cond.name) << ',' << region_text(cond) << ',' << cond.type << ','
          << (cond.hides_refinement ? 1 : 0) << ',' << csv_field(in.methods[m]) << ',' << s.trials
          << ',' << s.placed << ',' << csv_stats(s.e9) << ',' << csv_stats(s.euclid) << ','
          << csv_stats(s.fit) << ',' << exact(value_or_nan(s.extra_moves, s.extra_moves.mean))
          << ',' << exact(value_or_nan(s.extra_frames, s.extra_frames.mean)) << '\n';
      const std::string fig_row = csv_field(cond.name) + ',' + csv_field(in.methods[m]) + ',' +
                                  std::to_string(s.trials) + ',' + std::to_string(s.placed) + ',' +
                                  (s.e9.n ? exact(s.e9.mean) : "") + ',' +
                                  (s.e9.n ? exact(s.e9.std) : "") + '\n';
      if (cond.region == 'B') {
        fig_b << fig_row;
      } else {
        fig_a << fig_row;
      }
      char line[256];
      std::snprintf(line, sizeof(line), "%-31s %-24s %3d/%-3d  %s ± %s   %s/%s\n",
                    cond.name.c_str(), in.methods[m].c_str(), s.placed, s.trials,
                    fixed(value_or_nan(s.e9, s.e9.mean), 3).c_str(),
                    fixed(value_or_nan(s.e9, s.e9.std), 3).c_str(),
                    fixed(value_or_nan(s.extra_moves, s.extra_moves.mean), 1).c_str(),
                    fixed(value_or_nan(s.extra_frames, s.extra_frames.mean), 1).c_str());
      table << line;
    }
    doc["conditions"].push_back(jc);
    timing["conditions"].push_back(tc);
  }
  report.files.emplace_back("compare.json", doc.dump(2) + "\n");
  report.files.emplace_back("compare.csv", csv.str());
  report.files.emplace_back("timing.json", timing.dump(2) + "\n");
  const bool any_a = fig_a.str().size() > fig_header.size();
  const bool any_b = fig_b.str().size() > fig_header.size();
  if (any_a) {
    report.files.emplace_back(figure_data_file(kCompareAFigure), fig_a.str());
    report.figure_data.push_back(figure_data_file(kCompareAFigure));
  }
  if (any_b) {
    report.files.emplace_back(figure_data_file(kCompareBFigure), fig_b.str());
    report.figure_data.push_back(figure_data_file(kCompareBFigure));
  }
  report.table = table.str();
  report.document = std::move(doc);
  return report;
}

CompareReport write_compare_outputs(StagedOutput& out, const CompareInput& in) {
  CompareReport report = compare_report(in);
  for (const auto& [name, text] : report.files) out.write_text(name, text);
  return report;
}

namespace {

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

std::vector<Scenario> compare_conditions(const Scenario& base, bool paper, CompareInput& in) {
  in.scenario = base.file;
  in.seed = base.seed;
  in.target_pixels = base.target_pixels;
  std::vector<Scenario> scenarios;
  if (paper) {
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
  return scenarios;
}

CompareReport write_compare_folder(const std::string& out_dir, const CompareInput& in,
                                   const std::vector<std::string>& figure_formats) {
  StagedOutput out(out_dir, "compare");
  CompareReport report = write_compare_outputs(out, in);
  stage_provenance(out);
  out.commit();
  std::vector<std::filesystem::path> data;
  for (const auto& f : report.figure_data) data.push_back(std::filesystem::path(out_dir) / f);
  draw_figures(data, figure_formats, out_dir);
  return report;
}

}  // namespace sm7::app
