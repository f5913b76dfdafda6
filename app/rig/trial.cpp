#include "app/rig/trial.hpp"

#include "app/infra/json_util.hpp"
#include "app/scenario/joint_fields.hpp"
#include "app/rig/seed_streams.hpp"
#include "app/rig/sim_rig.hpp"
#include "app/rig/sim_setup.hpp"
#include "controller/vision_control_loop.hpp"
#include "vision/camera_model.hpp"

namespace sm7::app {
namespace {

Json optional_vec(const std::optional<Eigen::Vector2d>& v) {
  return v ? to_json_vec(*v) : Json(nullptr);
}

}  // namespace

Cell::Cell(const Scenario& scenario)
    : scenario_(scenario),
      world_(std::make_unique<sim::World>(scene_spec_for(scenario))),
      renderer_(std::make_unique<sim::Renderer>(*world_)) {}

std::uint64_t trial_seed(const Scenario& scenario, int trial) {
  return derive_seed(scenario.seed, {static_cast<std::uint64_t>(trial)});
}

Json run_trial(Cell& cell, int trial, StageTimes* times) {
  const ScopedTimer trial_timer(field(times, &StageTimes::trial_s));
  const Scenario& s = cell.scenario();
  const std::uint64_t seed = trial_seed(s, trial);
  cell.world().reset();
  sim::SimRobot robot(cell.world());
  SimArm arm(robot);
  SimRig rig(cell.world(), cell.renderer(), s, seed);
  arm.set_stage_times(times);
  rig.set_stage_times(times);
  controller::VisionControlLoop loop(arm, rig);
  const controller::LoopResult r = [&] {
    const ScopedTimer timer(field(times, &StageTimes::loop_s));
    return loop.run(s.trajectory);
  }();

  Json j;
  j["trial"] = trial;
  j["seed"] = seed;
  j["status"] = controller::to_string(r.status);
  j["message"] = r.message;
  j["target_mm"] = to_json_vec(s.target_mm);
  if (r.ok() && r.final_mm) {
    j["placement_error_rms_mm"] = controller::placement_error_rms_mm(*r.final_mm, s.target_mm);
    j["placement_error_mm"] = controller::placement_error_euclidean_mm(*r.final_mm, s.target_mm);
    j["final_joints"] = joints_json(*r.final_encoders);
    j["final_position_mm"] = to_json_vec(*r.final_mm);
    j["final_command"] = joints_json(*r.final_command);
  } else {
    for (const char* k : {"placement_error_rms_mm", "placement_error_mm", "final_joints",
                          "final_position_mm", "final_command"}) {
      j[k] = nullptr;
    }
  }
  if (r.final_estimate) {
    j["target_estimate_status"] = controller::to_string(r.final_estimate->status);
    j["target_residual_rms_px"] = r.final_estimate->residual_rms_px;
  }
  j["unsettled_moves"] = arm.unsettled_moves();
  j["simulated_time_s"] = arm.sim_time_s();

  j["cameras"] = Json::array();
  for (int c = 0; c < static_cast<int>(r.cameras.size()); ++c) {
    const controller::CameraResult& cam = r.cameras[c];
    Json jc;
    jc["name"] = cam.name;
    jc["fit_status"] = vision::to_string(cam.fit.status);
    jc["C"] = cam.valid() ? to_json_vec(Eigen::VectorXd(cam.fit.C)) : Json(nullptr);
    jc["fit_rms_px"] = cam.valid() ? Json(cam.fit.rms_px) : Json(nullptr);
    jc["fit_iterations"] = cam.fit.iterations;
    jc["samples_used"] = cam.samples_used;
    jc["missing_steps"] = cam.missing_steps;
    jc["target_px"] = optional_vec(cam.target_px);
    jc["target_truth_px"] = optional_vec(rig.target_exposure().at(c).truth_px);
    j["cameras"].push_back(jc);
  }

  j["steps"] = Json::array();
  for (const controller::StepRecord& step : r.steps) {
    Json js;
    js["step"] = step.step;
    js["joints"] = joints_json(step.encoders);
    js["F_mm"] = to_json_vec(step.F_mm);
    js["target_estimate_mm"] =
        step.target_estimate_mm ? to_json_vec(*step.target_estimate_mm) : Json(nullptr);
    js["cameras"] = Json::array();
    for (int c = 0; c < static_cast<int>(step.cameras.size()); ++c) {
      const Exposure& e = rig.exposures().at(step.step).at(c);
      const controller::CameraResult& cam = r.cameras[c];
      Json jc;
      jc["detected_px"] = optional_vec(step.cameras[c].pixel);
      jc["truth_px"] = optional_vec(e.truth_px);
      jc["truth_visible"] = e.centre_visible;
      // The final model's pixel for this step's F: the paper's "estimated results" of Figs 5-7.
      jc["model_px"] =
          cam.valid() ? to_json_vec(vision::project(cam.fit.C, step.F_mm)) : Json(nullptr);
      js["cameras"].push_back(jc);
    }
    j["steps"].push_back(js);
  }
  return j;
}

}  // namespace sm7::app
