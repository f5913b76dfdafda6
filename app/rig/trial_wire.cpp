#include "app/rig/trial_wire.hpp"

#include <nlohmann/json.hpp>
#include <stdexcept>

namespace sm7::app {
namespace {

using Wire = nlohmann::json;

template <int N>
Wire vec(const Eigen::Matrix<double, N, 1>& v) {
  Wire a = Wire::array();
  for (int i = 0; i < N; ++i) a.push_back(v[i]);
  return a;
}
template <int N>
Eigen::Matrix<double, N, 1> vec_from(const Wire& a) {
  Eigen::Matrix<double, N, 1> v;
  if (!a.is_array() || a.size() != N) throw std::runtime_error("trial wire: expected a vector");
  for (int i = 0; i < N; ++i) v[i] = a[i].get<double>();
  return v;
}
template <int N>
Wire opt(const std::optional<Eigen::Matrix<double, N, 1>>& v) {
  return v ? vec<N>(*v) : Wire(nullptr);
}
template <int N>
std::optional<Eigen::Matrix<double, N, 1>> opt_from(const Wire& a) {
  if (a.is_null()) return std::nullopt;
  return vec_from<N>(a);
}
Wire joints(const controller::JointSet& q) {
  return Wire::array({q.theta1_rad, q.theta2_rad, q.d3_mm, q.theta4_rad});
}
controller::JointSet joints_from(const Wire& a) {
  return {a.at(0).get<double>(), a.at(1).get<double>(), a.at(2).get<double>(),
          a.at(3).get<double>()};
}
template <typename E>
E enum_from(const Wire& v) {
  return static_cast<E>(v.get<int>());
}

}  // namespace

std::string to_wire(const TrialResult& r) {
  Wire w;
  w["trial"] = r.trial;
  w["seed"] = r.seed;
  w["status"] = static_cast<int>(r.status);
  w["message"] = r.message;
  w["target_mm"] = vec<3>(r.target_mm);
  if (r.placement) {
    const Placement& p = *r.placement;
    w["placement"] = {{"error_rms_mm", p.error_rms_mm},
                      {"error_euclid_mm", p.error_euclid_mm},
                      {"final_joints", joints(p.final_joints)},
                      {"final_position_mm", vec<3>(p.final_position_mm)},
                      {"final_command", joints(p.final_command)}};
  }
  if (r.final_estimate) {
    w["final_estimate"] = {{"status", static_cast<int>(r.final_estimate->status)},
                           {"residual_rms_px", r.final_estimate->residual_rms_px}};
  }
  w["unsettled_moves"] = r.unsettled_moves;
  w["simulated_time_s"] = r.simulated_time_s;
  w["method"] = r.method;
  w["extra_moves"] = r.extra_moves;
  w["extra_frames"] = r.extra_frames;
  w["method_wall_s"] = r.method_wall_s;
  w["cameras"] = Wire::array();
  for (const TrialCamera& c : r.cameras) {
    w["cameras"].push_back({{"name", c.name},
                            {"fit_status", static_cast<int>(c.fit_status)},
                            {"C", opt<6>(c.C)},
                            {"fit_rms_px", c.fit_rms_px ? Wire(*c.fit_rms_px) : Wire(nullptr)},
                            {"fit_iterations", c.fit_iterations},
                            {"samples_used", c.samples_used},
                            {"missing_steps", c.missing_steps},
                            {"target_px", opt<2>(c.target_px)},
                            {"target_truth_px", opt<2>(c.target_truth_px)}});
  }
  w["steps"] = Wire::array();
  for (const TrialStep& s : r.steps) {
    Wire cams = Wire::array();
    for (const StepCamera& c : s.cameras) {
      Wire cam = {{"detected_px", opt<2>(c.detected_px)},
                  {"truth_px", opt<2>(c.truth_px)},
                  {"truth_visible", c.truth_visible},
                  {"model_px", opt<2>(c.model_px)}};
      // A look while moving only (doubles cross exactly: nlohmann writes the shortest round trip).
      if (c.truth_time_s) cam["truth_time_s"] = *c.truth_time_s;
      if (c.blur_px) cam["blur_px"] = *c.blur_px;
      cams.push_back(std::move(cam));
    }
    w["steps"].push_back({{"step", s.step},
                          {"joints", joints(s.joints)},
                          {"F_mm", vec<3>(s.F_mm)},
                          {"target_estimate_mm", opt<3>(s.target_estimate_mm)},
                          {"cameras", cams}});
  }
  return w.dump();
}

TrialResult from_wire(const std::string& line) {
  try {
    const Wire w = Wire::parse(line);
    TrialResult r;
    r.trial = w.at("trial").get<int>();
    r.seed = w.at("seed").get<std::uint64_t>();
    r.status = enum_from<controller::LoopStatus>(w.at("status"));
    r.message = w.at("message").get<std::string>();
    r.target_mm = vec_from<3>(w.at("target_mm"));
    if (w.contains("placement")) {
      const Wire& p = w["placement"];
      r.placement =
          Placement{p.at("error_rms_mm").get<double>(), p.at("error_euclid_mm").get<double>(),
                    joints_from(p.at("final_joints")), vec_from<3>(p.at("final_position_mm")),
                    joints_from(p.at("final_command"))};
    }
    if (w.contains("final_estimate")) {
      const Wire& e = w["final_estimate"];
      r.final_estimate = TargetEstimate{enum_from<controller::JointEstimateStatus>(e.at("status")),
                                        e.at("residual_rms_px").get<double>()};
    }
    r.unsettled_moves = w.at("unsettled_moves").get<int>();
    r.simulated_time_s = w.at("simulated_time_s").get<double>();
    r.method = w.at("method").get<std::string>();
    r.extra_moves = w.at("extra_moves").get<int>();
    r.extra_frames = w.at("extra_frames").get<int>();
    r.method_wall_s = w.at("method_wall_s").get<double>();
    for (const Wire& c : w.at("cameras")) {
      TrialCamera cam;
      cam.name = c.at("name").get<std::string>();
      cam.fit_status = enum_from<vision::FitStatus>(c.at("fit_status"));
      cam.C = opt_from<6>(c.at("C"));
      if (!c.at("fit_rms_px").is_null()) cam.fit_rms_px = c["fit_rms_px"].get<double>();
      cam.fit_iterations = c.at("fit_iterations").get<int>();
      cam.samples_used = c.at("samples_used").get<int>();
      cam.missing_steps = c.at("missing_steps").get<std::vector<int>>();
      cam.target_px = opt_from<2>(c.at("target_px"));
      cam.target_truth_px = opt_from<2>(c.at("target_truth_px"));
      r.cameras.push_back(std::move(cam));
    }
    for (const Wire& s : w.at("steps")) {
      TrialStep step;
      step.step = s.at("step").get<int>();
      step.joints = joints_from(s.at("joints"));
      step.F_mm = vec_from<3>(s.at("F_mm"));
      step.target_estimate_mm = opt_from<3>(s.at("target_estimate_mm"));
      for (const Wire& c : s.at("cameras")) {
        StepCamera cam;
        cam.detected_px = opt_from<2>(c.at("detected_px"));
        cam.truth_px = opt_from<2>(c.at("truth_px"));
        cam.truth_visible = c.at("truth_visible").get<bool>();
        cam.model_px = opt_from<2>(c.at("model_px"));
        if (c.contains("truth_time_s")) cam.truth_time_s = c["truth_time_s"].get<double>();
        if (c.contains("blur_px")) cam.blur_px = c["blur_px"].get<double>();
        step.cameras.push_back(std::move(cam));
      }
      r.steps.push_back(std::move(step));
    }
    return r;
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(std::string("trial wire: malformed result from a worker: ") +
                             e.what());
  }
}

}  // namespace sm7::app
