#include "app/report/report.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "app/report/figures.hpp"
#include "app/infra/json_util.hpp"
#include "core/gray_image.hpp"

namespace sm7::app {
namespace {

std::string csv_number(const Json& v) {
  if (v.is_null()) return "";
  std::ostringstream s;
  s.precision(10);
  s << v.get<double>();
  return s.str();
}

std::string csv_pair(const Json& v) {
  if (v.is_null()) return ",";
  return csv_number(v[0]) + "," + csv_number(v[1]);
}

}  // namespace

Stats stats_of(const std::vector<double>& values) {
  Stats s;
  s.n = static_cast<int>(values.size());
  if (s.n == 0) return s;
  s.min = *std::min_element(values.begin(), values.end());
  s.max = *std::max_element(values.begin(), values.end());
  double sum = 0.0;
  for (double v : values) sum += v;
  s.mean = sum / s.n;
  double ss = 0.0;
  for (double v : values) ss += (v - s.mean) * (v - s.mean);
  s.std = s.n > 1 ? std::sqrt(ss / (s.n - 1)) : 0.0;
  return s;
}

Json to_json(const Stats& s) {
  if (s.n == 0)
    return Json{{"n", 0}, {"mean", nullptr}, {"std", nullptr}, {"min", nullptr}, {"max", nullptr}};
  return Json{{"n", s.n}, {"mean", s.mean}, {"std", s.std}, {"min", s.min}, {"max", s.max}};
}

Json summarize_trials(const std::vector<Json>& trials) {
  std::vector<double> rms, euclid, fit;
  int placed = 0;
  for (const Json& t : trials) {
    if (!t["placement_error_rms_mm"].is_null()) {
      ++placed;
      rms.push_back(t["placement_error_rms_mm"]);
      euclid.push_back(t["placement_error_mm"]);
    }
    for (const Json& c : t["cameras"]) {
      if (!c["fit_rms_px"].is_null()) fit.push_back(c["fit_rms_px"]);
    }
  }
  Json s;
  s["trials"] = trials.size();
  s["trials_placed"] = placed;
  s["placement_error_rms_mm"] = to_json(stats_of(rms));
  s["placement_error_mm"] = to_json(stats_of(euclid));
  s["fit_rms_px"] = to_json(stats_of(fit));
  return s;
}

Json result_document(const Scenario& scenario, const std::vector<Json>& trials) {
  Json doc;
  doc["scenario"] = scenario.file;
  doc["name"] = scenario.name;
  doc["seed"] = scenario.seed;
  doc["steps"] = scenario.trajectory.size();
  doc["pixel_convention"] = kPixelConvention;
  doc["trials"] = Json::array();
  for (const Json& t : trials) {
    Json copy = t;
    copy.erase("steps");
    Json estimates = Json::array();
    for (const Json& step : t["steps"]) estimates.push_back(step["target_estimate_mm"]);
    copy["target_estimate_by_step_mm"] = estimates;
    doc["trials"].push_back(copy);
  }
  doc["summary"] = summarize_trials(trials);
  return doc;
}

std::string steps_csv(const std::vector<Json>& trials) {
  std::ostringstream csv;
  csv << "trial,step,camera,theta1_deg,theta2_deg,d3_mm,theta4_deg,Fx_mm,Fy_mm,Fz_mm,"
         "detected_x_px,detected_y_px,truth_x_px,truth_y_px,truth_visible,model_x_px,model_y_px,"
         "target_estimate_x_mm,target_estimate_y_mm,target_estimate_z_mm\n";
  for (const Json& t : trials) {
    for (const Json& step : t["steps"]) {
      const Json& q = step["joints"];
      const Json& F = step["F_mm"];
      const Json& est = step["target_estimate_mm"];
      for (std::size_t c = 0; c < step["cameras"].size(); ++c) {
        const Json& cam = step["cameras"][c];
        csv << t["trial"].get<int>() << ',' << step["step"].get<int>() << ','
            << t["cameras"][c]["name"].get<std::string>() << ',' << csv_number(q["theta1_deg"])
            << ',' << csv_number(q["theta2_deg"]) << ',' << csv_number(q["d3_mm"]) << ','
            << csv_number(q["theta4_deg"]) << ',' << csv_number(F[0]) << ',' << csv_number(F[1])
            << ',' << csv_number(F[2]) << ',' << csv_pair(cam["detected_px"]) << ','
            << csv_pair(cam["truth_px"]) << ',' << (cam["truth_visible"].get<bool>() ? 1 : 0) << ','
            << csv_pair(cam["model_px"]) << ',';
        if (est.is_null()) {
          csv << ",,";
        } else {
          csv << csv_number(est[0]) << ',' << csv_number(est[1]) << ',' << csv_number(est[2]);
        }
        csv << '\n';
      }
    }
  }
  return csv.str();
}

void write_run_outputs(StagedOutput& out, const std::string& prefix, const Scenario& scenario,
                       const std::vector<Json>& trials) {
  out.write_text(prefix + "result.json", result_document(scenario, trials).dump(2) + "\n");
  out.write_text(prefix + "steps.csv", steps_csv(trials));
  if (!trials.empty())
    out.write_bytes(prefix + "tracks.png", pixel_tracks_png(scenario, trials.front()));
}

}  // namespace sm7::app
