#include "app/report/report.hpp"

#include <algorithm>
#include <sstream>
#include <utility>

#include "app/report/figure_data.hpp"
#include "app/report/figures.hpp"
#include "app/scenario/joint_fields.hpp"
#include "app/scenario/motion_keys.hpp"
#include "core/gray_image.hpp"

namespace sm7::app {
namespace {

std::string csv_number(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

template <int N>
std::string csv_numbers(const std::optional<Eigen::Matrix<double, N, 1>>& v) {
  std::string out;
  for (int i = 0; i < N; ++i) {
    if (i > 0) out += ',';
    if (v) out += csv_number((*v)[i]);
  }
  return out;
}

}  // namespace

TrialsSummary summarize_trials(const std::vector<TrialResult>& trials) {
  std::vector<double> rms, euclid, fit;
  TrialsSummary s;
  s.trials = static_cast<int>(trials.size());
  for (const TrialResult& t : trials) {
    if (t.placement) {
      ++s.placed;
      rms.push_back(t.placement->error_rms_mm);
      euclid.push_back(t.placement->error_euclid_mm);
    }
    for (const TrialCamera& c : t.cameras) {
      if (c.fit_rms_px) fit.push_back(*c.fit_rms_px);
    }
  }
  s.placement_rms_mm = stats_of(rms);
  s.placement_euclid_mm = stats_of(euclid);
  s.fit_rms_px = stats_of(fit);
  return s;
}

Json to_json(const TrialsSummary& s) {
  Json j;
  j["trials"] = s.trials;
  j["trials_placed"] = s.placed;
  j["placement_error_rms_mm"] = to_json(s.placement_rms_mm);
  j["placement_error_euclid_mm"] = to_json(s.placement_euclid_mm);
  j["fit_rms_px"] = to_json(s.fit_rms_px);
  return j;
}

std::string method_failures_text(const std::vector<TrialResult>& trials) {
  std::vector<std::pair<std::string, int>> seen;
  for (const TrialResult& t : trials) {
    if (t.status != controller::LoopStatus::kMethodFailed) continue;
    const auto it =
        std::find_if(seen.begin(), seen.end(), [&](const auto& s) { return s.first == t.message; });
    if (it == seen.end()) {
      seen.emplace_back(t.message, 1);
    } else {
      ++it->second;
    }
  }
  std::string text;
  for (const auto& [message, n] : seen) {
    text += "sm7sim: " + std::to_string(n) + (n == 1 ? " trial" : " trials") +
            " failed: " + message + "\n";
  }
  return text;
}

Json trial_json(const TrialResult& t) {
  Json j;
  j["trial"] = t.trial;
  j["seed"] = seed_json(t.seed);
  j["status"] = controller::to_string(t.status);
  j["message"] = t.message;
  j["target_mm"] = to_json_vec(t.target_mm);
  if (t.placement) {
    j["placement_error_rms_mm"] = t.placement->error_rms_mm;
    j["placement_error_euclid_mm"] = t.placement->error_euclid_mm;
    j["final_joints"] = joints_json(t.placement->final_joints);
    j["final_position_mm"] = to_json_vec(t.placement->final_position_mm);
    j["final_command"] = joints_json(t.placement->final_command);
  } else {
    for (const char* k : {"placement_error_rms_mm", "placement_error_euclid_mm", "final_joints",
                          "final_position_mm", "final_command"}) {
      j[k] = nullptr;
    }
  }
  if (t.final_estimate) {
    j["target_estimate_status"] = controller::to_string(t.final_estimate->status);
    j["target_residual_rms_px"] = t.final_estimate->residual_rms_px;
  }
  j["unsettled_moves"] = t.unsettled_moves;
  j["simulated_time_s"] = t.simulated_time_s;
  if (t.method != "paper") {  // the paper's method writes what it always wrote
    j["method"] = t.method;
    j["extra_moves"] = t.extra_moves;
    j["extra_frames"] = t.extra_frames;
  }
  j["cameras"] = Json::array();
  for (const TrialCamera& c : t.cameras) {
    Json jc;
    jc["name"] = c.name;
    jc["fit_status"] = vision::to_string(c.fit_status);
    jc["C"] = c.C ? to_json_vec(Eigen::VectorXd(*c.C)) : Json(nullptr);
    jc["fit_rms_px"] = c.fit_rms_px ? Json(*c.fit_rms_px) : Json(nullptr);
    jc["fit_iterations"] = c.fit_iterations;
    jc["samples_used"] = c.samples_used;
    jc["missing_steps"] = c.missing_steps;
    jc["target_px"] = optional_json(c.target_px);
    jc["target_truth_px"] = optional_json(c.target_truth_px);
    j["cameras"].push_back(jc);
  }
  Json estimates = Json::array();
  for (const TrialStep& step : t.steps) estimates.push_back(optional_json(step.target_estimate_mm));
  j["target_estimate_by_step_mm"] = estimates;
  // A loop that looked while moving: the timed ground truth of every step's frames, per camera
  // (the moment each truth refers to and the blur extent); absent for a loop that settled.
  bool timed = false;
  for (const TrialStep& step : t.steps)
    for (const StepCamera& c : step.cameras) timed = timed || c.truth_time_s.has_value();
  if (timed) {
    Json by_step = Json::array();
    for (const TrialStep& step : t.steps) {
      Json cams = Json::array();
      for (const StepCamera& c : step.cameras) {
        cams.push_back({{"truth_time_s", c.truth_time_s ? Json(*c.truth_time_s) : Json(nullptr)},
                        {"blur_px", c.blur_px ? Json(*c.blur_px) : Json(nullptr)}});
      }
      by_step.push_back(cams);
    }
    j["timed_truth_by_step"] = by_step;
  }
  return j;
}

Json target_pixels_json(TargetPixels p) {
  return {{"target_pixels", to_string(p)}, {"target_pixels_ideal", p == TargetPixels::kProjection}};
}

Json result_document(const Scenario& scenario, const std::vector<TrialResult>& trials) {
  Json doc;
  doc["scenario"] = scenario.file;
  doc["name"] = scenario.name;
  doc["seed"] = seed_json(scenario.seed);
  doc["steps"] = scenario.trajectory.size();
  doc["pixel_convention"] = kPixelConvention;
  doc.update(target_pixels_json(scenario.target_pixels));
  if (scenario.method.name != "paper" || !scenario.method.parameters.empty()) {
    doc["method"] = scenario.method.text();
  }
  if (scenario.motion.continuous()) {  // a loop that settles writes what it always wrote
    // The setpoint's mean tool speed: the chords between the steps' (1) over the path's time.
    const double path_mm = tool_path_mm(scenario.trajectory);
    const double gaps = static_cast<double>(scenario.trajectory.size()) - 1.0;
    doc["motion"] = {{"mode", "continuous"},
                     {"step_time_ms", scenario.motion.step_time_ms},
                     {"tool_path_mm", path_mm},
                     {"tool_speed_mean_mm_s",
                      gaps > 0.0 ? 1000.0 * path_mm / (gaps * scenario.motion.step_time_ms) : 0.0},
                     {"compensate", scenario.motion.compensate}};
  }
  doc["trials"] = Json::array();
  for (const TrialResult& t : trials) doc["trials"].push_back(trial_json(t));
  doc["summary"] = to_json(summarize_trials(trials));
  return doc;
}

std::string steps_csv(const std::vector<TrialResult>& trials) {
  // A loop that looked while moving adds two columns: the moment the truth refers to and the blur.
  bool timed = false;
  for (const TrialResult& t : trials)
    for (const TrialStep& step : t.steps)
      for (const StepCamera& c : step.cameras) timed = timed || c.truth_time_s.has_value();
  std::ostringstream csv;
  csv << "trial,step,camera,theta1_deg,theta2_deg,d3_mm,theta4_deg,Fx_mm,Fy_mm,Fz_mm,"
         "detected_x_px,detected_y_px,truth_x_px,truth_y_px,truth_visible,model_x_px,model_y_px,"
         "target_estimate_x_mm,target_estimate_y_mm,target_estimate_z_mm"
      << (timed ? ",truth_time_s,blur_px" : "") << '\n';
  for (const TrialResult& t : trials) {
    for (const TrialStep& step : t.steps) {
      // The joints as the files spell them (degrees), the same numbers as result.json's.
      const Json q = joints_json(step.joints);
      for (std::size_t c = 0; c < step.cameras.size(); ++c) {
        const StepCamera& cam = step.cameras[c];
        csv << t.trial << ',' << step.step << ',' << t.cameras[c].name << ','
            << csv_number(q["theta1_deg"].get<double>()) << ','
            << csv_number(q["theta2_deg"].get<double>()) << ','
            << csv_number(q["d3_mm"].get<double>()) << ','
            << csv_number(q["theta4_deg"].get<double>()) << ','
            << csv_numbers<3>(std::optional<Eigen::Vector3d>(step.F_mm)) << ','
            << csv_numbers<2>(cam.detected_px) << ',' << csv_numbers<2>(cam.truth_px) << ','
            << (cam.truth_visible ? 1 : 0) << ',' << csv_numbers<2>(cam.model_px) << ','
            << csv_numbers<3>(step.target_estimate_mm);
        if (timed) {
          csv << ',' << (cam.truth_time_s ? csv_number(*cam.truth_time_s) : "") << ','
              << (cam.blur_px ? csv_number(*cam.blur_px) : "");
        }
        csv << '\n';
      }
    }
  }
  return csv.str();
}

std::vector<std::string> write_run_outputs(StagedOutput& out, const std::string& prefix,
                                           const Scenario& scenario,
                                           const std::vector<TrialResult>& trials) {
  out.write_text(prefix + "result.json", result_document(scenario, trials).dump(2) + "\n");
  out.write_text(prefix + "steps.csv", steps_csv(trials));
  if (trials.empty()) return {};
  const std::string tracks = prefix + figure_data_file(kTracksFigure);
  out.write_text(tracks, tracks_data_csv(scenario.name, trials.front()));
  return {tracks};
}

}  // namespace sm7::app
