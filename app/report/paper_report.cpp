#include "app/report/paper_report.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "app/infra/format.hpp"
#include "app/infra/stats.hpp"
#include "app/report/figure_data.hpp"
#include "app/report/figures.hpp"
#include "app/report/report.hpp"
#include "app/report/results_table.hpp"

namespace sm7::app {
PaperReport write_paper_outputs(StagedOutput& out, const Scenario& base,
                                const std::vector<PaperCondition>& conditions,
                                const std::vector<TrialResult>& results, int trials_per_condition) {
  Json summary;
  summary["scenario"] = base.file;
  summary["seed"] = seed_json(base.seed);
  summary["trials_per_condition"] = trials_per_condition;
  summary["conditions"] = Json::array();
  std::ostringstream csv;
  // placement_error_rms_*: equation (9); placement_error_euclid_*: the Euclidean distance.
  csv << "condition,region,type,trials_placed,placement_error_rms_mean_mm,"
         "placement_error_rms_std_mm,placement_error_rms_min_mm,placement_error_rms_max_mm,"
         "placement_error_euclid_mean_mm,fit_rms_min_px,fit_rms_max_px,"
         "paper_placement_error_rms_mm,paper_fit_error_px\n";
  std::vector<PlacementBars> bars_a, bars_b;
  std::vector<std::string> figure_data;
  std::ostringstream table;
  table << "condition     placed | " << kPlacementColumnsHeader
        << " | paper          | fit error (8), px: min - max | paper\n";
  bool all_placed = true;
  for (std::size_t c = 0; c < conditions.size(); ++c) {
    const PaperCondition& cond = conditions[c];
    const std::vector<TrialResult> trials(
        results.begin() + static_cast<long>(c * trials_per_condition),
        results.begin() + static_cast<long>((c + 1) * trials_per_condition));
    for (std::string& f : write_run_outputs(out, cond.name + "/", cond.scenario, trials))
      figure_data.push_back(std::move(f));
    const TrialsSummary s = summarize_trials(trials);
    const Stats& e = s.placement_rms_mm;
    const Stats& f = s.fit_rms_px;
    all_placed = all_placed && s.placed == trials_per_condition;
    Json row;
    row["condition"] = cond.name;
    row["region"] = std::string(1, cond.region);
    row["type"] = cond.type;
    row["summary"] = to_json(s);
    row["paper_placement_error_rms_mm"] =
        std::isfinite(cond.paper_placement_mm) ? Json(cond.paper_placement_mm) : Json(nullptr);
    row["paper_placement_error_rms_text"] = cond.paper_placement_text;
    row["paper_fit_error_px"] = cond.paper_fit_text;
    summary["conditions"].push_back(row);
    csv << cond.name << ',' << cond.region << ',' << cond.type << ',' << s.placed << ','
        << fixed(value_or_nan(e, e.mean), 6) << ',' << fixed(value_or_nan(e, e.std), 6) << ','
        << fixed(value_or_nan(e, e.min), 6) << ',' << fixed(value_or_nan(e, e.max), 6) << ','
        << fixed(value_or_nan(s.placement_euclid_mm, s.placement_euclid_mm.mean), 6) << ','
        << fixed(value_or_nan(f, f.min), 6) << ',' << fixed(value_or_nan(f, f.max), 6) << ','
        << (std::isfinite(cond.paper_placement_mm) ? fixed(cond.paper_placement_mm) : "") << ",\""
        << cond.paper_fit_text << "\"\n";
    char line[256];
    std::snprintf(line, sizeof(line), "%-13s %s| %s | %-14s | %18s - %-7s | %s\n",
                  cond.name.c_str(), placed_column(s.placed, trials_per_condition).c_str(),
                  placement_columns(e).c_str(),
                  (std::isfinite(cond.paper_placement_mm) ? fixed(cond.paper_placement_mm)
                                                          : std::string("0.504-0.577"))
                      .c_str(),
                  fixed(value_or_nan(f, f.min)).c_str(), fixed(value_or_nan(f, f.max)).c_str(),
                  cond.paper_fit_text.c_str());
    table << line;
    const PlacementBars bar{cond.name,
                            cond.region == '-' ? "none" : std::to_string(cond.type),
                            s.placed,
                            value_or_nan(e, e.mean),
                            value_or_nan(e, e.std),
                            cond.paper_placement_mm,
                            cond.paper_placement_low_mm,
                            cond.paper_placement_high_mm};
    if (cond.region != 'B') bars_a.push_back(bar);
    if (cond.region != 'A') bars_b.push_back(bar);
  }
  out.write_text("summary.json", summary.dump(2) + "\n");
  out.write_text("summary.csv", csv.str());
  // Figs 8-9: region A's types beside no obstacle, region B's likewise.
  out.write_text(figure_data_file(kRegionAFigure), placement_bars_csv(bars_a));
  out.write_text(figure_data_file(kRegionBFigure), placement_bars_csv(bars_b));
  figure_data.push_back(figure_data_file(kRegionAFigure));
  figure_data.push_back(figure_data_file(kRegionBFigure));
  return {table.str(), all_placed, figure_data};
}

}  // namespace sm7::app
