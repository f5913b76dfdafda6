#include "app/sweep/sweep_report.hpp"

#include <algorithm>
#include <map>
#include <sstream>
#include <utility>

#include "app/infra/format.hpp"
#include "app/infra/stats.hpp"
#include "app/report/results_table.hpp"
#include "app/sweep/key_path.hpp"

namespace sm7::app {
namespace {

// A parameter's value in a CSV field or a panel title: a string as it is, anything else as JSON.
std::string value_field(const Json& v) {
  if (v.is_string()) return v.get<std::string>();
  return v.is_number() ? exact(v.get<double>()) : v.dump();
}

double number_or_nan(const Json& v) {
  return v.is_number() ? v.get<double>() : std::numeric_limits<double>::quiet_NaN();
}

std::vector<std::string> keys_of(const Json& sweep) {
  std::vector<std::string> keys;
  for (const auto& p : sweep.at("parameters")) keys.push_back(p.at("key").get<std::string>());
  return keys;
}

std::string stats_fields(const Stats& s, bool with_std) {
  std::string out = exact(value_or_nan(s, s.mean));
  if (with_std) out += "," + exact(s.n > 1 ? s.std : std::numeric_limits<double>::quiet_NaN());
  return out + "," + exact(value_or_nan(s, s.max));
}

// The lists summarize_trials (app/report) takes its statistics over, from the point's trials.
struct PointStats {
  int trials = 0, placed = 0;
  Stats rms, euclid, fit;
  long looks = 0, missed = 0;  // every camera's trajectory looks, and those that found no tag
  double missed_fraction() const {
    return looks > 0 ? static_cast<double>(missed) / static_cast<double>(looks)
                     : std::numeric_limits<double>::quiet_NaN();
  }
};
PointStats point_stats(const Json& point) {
  std::vector<double> rms, euclid, fit;
  PointStats s;
  for (const auto& t : point.at("trials")) {
    ++s.trials;
    if (t.at("placement_error_rms_mm").is_number()) {
      ++s.placed;
      rms.push_back(t.at("placement_error_rms_mm").get<double>());
      euclid.push_back(t.at("placement_error_euclid_mm").get<double>());
    }
    for (const auto& c : t.at("cameras")) {
      if (c.at("fit_rms_px").is_number()) fit.push_back(c.at("fit_rms_px").get<double>());
      const auto missing = static_cast<long>(c.at("missing_steps").size());
      s.missed += missing;
      s.looks += missing + c.at("samples_used").get<long>();
    }
  }
  s.rms = stats_of(rms);
  s.euclid = stats_of(euclid);
  s.fit = stats_of(fit);
  return s;
}

// A parameter in words and its unit (key_words, key_unit): a parameter of several keys is its name,
// with the unit its keys share.
std::pair<std::string, std::string> parameter_words(const Json& parameter) {
  const std::string name = parameter.at("key").get<std::string>();
  std::vector<KeyPath> paths;
  for (const auto& k : parameter.at("keys"))
    if (auto path = parse_key_path(k.get<std::string>())) paths.push_back(*path);
  if (paths.empty()) return {name, ""};
  const std::string unit = key_unit(paths.front());
  if (paths.size() == 1) return {key_words(paths.front()), unit};
  for (const auto& path : paths)
    if (key_unit(path) != unit) return {name, ""};
  return {name, unit};
}

// "trajectory approach z, mm": an axis's label.
std::string parameter_label(const Json& parameter) {
  const auto [words, unit] = parameter_words(parameter);
  return unit.empty() ? words : words + ", " + unit;
}

// "trajectory approach z = 132.3 mm": a panel's value of a parameter.
std::string parameter_value(const Json& parameter, const Json& value) {
  const auto [words, unit] = parameter_words(parameter);
  return words + " = " + value_field(value) + (unit.empty() ? "" : " " + unit);
}

// Columns padded to their widest cell, then the placement error (9) as `paper` prints it
// (app/report/results_table.hpp) and the worst camera's fit error (8).
std::string results_table(const std::vector<std::string>& keys,
                          const std::vector<std::vector<std::string>>& cells,
                          const std::vector<PointStats>& stats) {
  std::vector<std::string> head{"point"};
  for (const auto& k : keys)
    if (k != "method") head.push_back(k);
  head.push_back("method");
  std::vector<std::size_t> width(head.size());
  for (std::size_t c = 0; c < head.size(); ++c) {
    width[c] = head[c].size();
    for (const auto& row : cells) width[c] = std::max(width[c], row[c].size());
  }
  const auto line = [&](const std::vector<std::string>& row) {
    std::string out;
    for (std::size_t c = 0; c < row.size(); ++c)
      out += row[c] + std::string(width[c] - row[c].size() + 1, ' ');
    return out;
  };
  std::string table =
      line(head) + "placed | " + kPlacementColumnsHeader + " | fit error (8), px: max\n";
  for (std::size_t r = 0; r < cells.size(); ++r) {
    const PointStats& s = stats[r];
    table += line(cells[r]) + placed_column(s.placed, s.trials) + "| " + placement_columns(s.rms) +
             " | " + fixed(value_or_nan(s.fit, s.fit.max)) + "\n";
  }
  return table;
}

}  // namespace

bool is_sweep_column(const std::string& name) {
  if (name == "point") return true;
  for (const char* c : kSweepCsvColumns)
    if (name == c) return true;
  for (const char* c : kSweepSummaryColumns)
    if (name == c) return true;
  return false;
}

SweepFiles sweep_files(const Json& sweep, const std::vector<Json>& points) {
  const std::vector<std::string> keys = keys_of(sweep);
  std::ostringstream rows, summary;
  rows << "point";
  summary << "point";
  // A varied `method` is in the method column (one column of that name), not also among the values.
  for (const auto& k : keys)
    if (k != "method") rows << "," << csv_field(k), summary << "," << csv_field(k);
  for (const char* c : kSweepCsvColumns) rows << "," << c;
  for (const char* c : kSweepSummaryColumns) summary << "," << c;
  rows << "\n";
  summary << "\n";
  // The table for stdout: the point, its values, the method, then as `paper` prints its own.
  std::vector<std::vector<std::string>> cells;  // per point: its index, values and method
  std::vector<PointStats> cell_stats;
  Json summary_json;
  summary_json["name"] = sweep.at("name");
  summary_json["points"] = Json::array();
  for (const Json& p : points) {
    std::string values;
    for (const auto& k : keys)
      if (k != "method") values += "," + csv_field(value_field(p.at("parameters").at(k)));
    // The scenario's method; a point the loader refused has none: the varied value, if any.
    std::string method = p.at("method").get<std::string>();
    if (method.empty() && p.at("parameters").contains("method"))
      method = value_field(p.at("parameters").at("method"));
    const std::string head =
        std::to_string(p.at("point").get<int>()) + values + "," + csv_field(method);
    const std::string status = p.at("status").get<std::string>();
    if (status == "invalid") {
      rows << head << ",,,invalid,,,,,,," << csv_field(p.at("message").get<std::string>()) << "\n";
    }
    for (const auto& t : p.at("trials")) {
      rows << head << "," << t.at("trial").get<int>() << "," << t.at("seed").get<std::string>()
           << "," << csv_field(t.at("status").get<std::string>());
      const Json& f = t.at("final_position_mm");
      for (int i = 0; i < 3; ++i) {
        rows << ","
             << (f.is_array() ? exact(f[i].get<double>() - t.at("target_mm")[i].get<double>())
                              : std::string());
      }
      double fit_max = std::numeric_limits<double>::quiet_NaN();
      for (const auto& c : t.at("cameras")) {
        if (c.at("fit_rms_px").is_number() &&
            !(c.at("fit_rms_px").get<double>() <= fit_max))  // the first, or a larger one
          fit_max = c.at("fit_rms_px").get<double>();
      }
      rows << "," << exact(number_or_nan(t.at("placement_error_rms_mm"))) << ","
           << exact(number_or_nan(t.at("placement_error_euclid_mm"))) << "," << exact(fit_max)
           << "," << csv_field(t.at("message").get<std::string>()) << "\n";
    }
    const PointStats s = point_stats(p);
    cells.push_back({std::to_string(p.at("point").get<int>())});
    for (const auto& k : keys)
      if (k != "method") cells.back().push_back(value_field(p.at("parameters").at(k)));
    cells.back().push_back(status == "invalid" ? (method.empty() ? "" : method + " ") + "(invalid)"
                                               : method);
    cell_stats.push_back(s);
    summary << head << "," << status << "," << s.trials << "," << s.placed << ","
            << stats_fields(s.rms, true) << "," << stats_fields(s.euclid, true) << ","
            << stats_fields(s.fit, false) << "," << exact(s.missed_fraction()) << ","
            << csv_field(p.at("message").get<std::string>()) << "\n";
    Json j;
    j["point"] = p.at("point");
    j["parameters"] = p.at("parameters");
    j["method"] = p.at("method");
    for (const char* key : {"target_pixels", "target_pixels_ideal"}) {
      if (p.contains(key)) j[key] = p.at(key);  // a valid point's (target_pixels_json)
    }
    j["status"] = status;
    j["message"] = p.at("message");
    j["trials"] = s.trials;
    j["trials_placed"] = s.placed;
    j["placement_error_rms_mm"] = to_json(s.rms);
    j["placement_error_euclid_mm"] = to_json(s.euclid);
    j["fit_rms_px"] = to_json(s.fit);
    j["looks_missed_fraction"] = s.looks > 0 ? Json(s.missed_fraction()) : Json(nullptr);
    summary_json["points"].push_back(j);
  }

  // The figure's data: for every varied key (but `method`) whose values are all numbers, a row per
  // valid point: its value, the panel (the other grid keys' values) and the method.
  std::ostringstream figure;
  bool any = false;
  figure << "parameter,label,x,panel,method,placement_error_rms_mean_mm,placement_error_rms_std_mm,"
            "trials_placed,looks_missed_fraction\n";
  const Json& params = sweep.at("parameters");
  for (std::size_t j = 0; j < keys.size(); ++j) {
    if (keys[j] == "method") continue;
    bool numbers = true;
    for (const Json& p : points)
      if (p.at("status") != "invalid" && !p.at("parameters").at(keys[j]).is_number())
        numbers = false;
    if (!numbers) continue;
    for (const Json& p : points) {
      if (p.at("status") == "invalid") continue;
      std::string panel;
      for (std::size_t k = 0; k < keys.size(); ++k) {
        if (k == j || keys[k] == "method" || params[k].at("random").get<bool>()) continue;
        panel += (panel.empty() ? "" : "; ") +
                 parameter_value(params[k], p.at("parameters").at(keys[k]));
      }
      const PointStats s = point_stats(p);
      figure << csv_field(keys[j]) << "," << csv_field(parameter_label(params[j])) << ","
             << exact(p.at("parameters").at(keys[j]).get<double>()) << "," << csv_field(panel)
             << "," << csv_field(p.at("method").get<std::string>()) << ","
             << exact(value_or_nan(s.rms, s.rms.mean)) << ","
             << exact(s.rms.n > 1 ? s.rms.std : std::numeric_limits<double>::quiet_NaN()) << ","
             << s.placed << "," << exact(s.missed_fraction()) << "\n";
      any = true;
    }
  }
  return {rows.str(), summary.str(), summary_json.dump(2) + "\n", any ? figure.str() : "",
          results_table(keys, cells, cell_stats)};
}

}  // namespace sm7::app
