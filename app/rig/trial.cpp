#include "app/rig/trial.hpp"

#include "app/rig/sim_rig.hpp"
#include "app/rig/sim_setup.hpp"
#include "controller/vision_control_loop.hpp"
#include "core/seeds.hpp"
#include "vision/camera_model.hpp"

namespace sm7::app {
Cell::Cell(const Scenario& scenario)
    : scenario_(scenario),
      world_(std::make_unique<sim::World>(scene_spec_for(scenario))),
      renderer_(std::make_unique<sim::Renderer>(*world_)) {}

std::uint64_t trial_seed(const Scenario& scenario, int trial) {
  return derive_seed(scenario.seed, {static_cast<std::uint64_t>(trial)});
}

TrialResult run_trial(Cell& cell, int trial, StageTimes* times) {
  const ScopedTimer trial_timer(field(times, &StageTimes::trial_s));
  const Scenario& s = cell.scenario();
  const std::uint64_t seed = trial_seed(s, trial);
  cell.world().reset();
  sim::SimRobot robot(cell.world());
  SimArm arm(robot);
  SimRig rig(cell.world(), cell.renderer(), s, seed);
  arm.set_stage_times(times);
  rig.set_stage_times(times);
  controller::LoopOptions options;
  options.estimator.max_residual_px = s.max_residual_px;
  controller::VisionControlLoop loop(arm, rig, options);
  const controller::LoopResult r = [&] {
    const ScopedTimer timer(field(times, &StageTimes::loop_s));
    return loop.run(s.trajectory);
  }();

  TrialResult t;
  t.trial = trial;
  t.seed = seed;
  t.status = r.status;
  t.message = r.message;
  t.target_mm = s.target_mm;
  if (r.ok() && r.final_mm) {
    t.placement = Placement{controller::placement_error_rms_mm(*r.final_mm, s.target_mm),
                            controller::placement_error_euclidean_mm(*r.final_mm, s.target_mm),
                            *r.final_encoders, *r.final_mm, *r.final_command};
  }
  if (r.final_estimate) {
    t.final_estimate = TargetEstimate{r.final_estimate->status, r.final_estimate->residual_rms_px};
  }
  t.unsettled_moves = arm.unsettled_moves();
  t.simulated_time_s = arm.sim_time_s();

  for (int c = 0; c < static_cast<int>(r.cameras.size()); ++c) {
    const controller::CameraResult& cam = r.cameras[c];
    TrialCamera tc;
    tc.name = cam.name;
    tc.fit_status = cam.fit.status;
    if (cam.valid()) tc.C = cam.fit.C, tc.fit_rms_px = cam.fit.rms_px;
    tc.fit_iterations = cam.fit.iterations;
    tc.samples_used = cam.samples_used;
    tc.missing_steps = cam.missing_steps;
    tc.target_px = cam.target_px;
    tc.target_truth_px = rig.target_exposure().at(c).truth_px;
    t.cameras.push_back(std::move(tc));
  }

  for (const controller::StepRecord& step : r.steps) {
    TrialStep ts;
    ts.step = step.step;
    ts.joints = step.encoders;
    ts.F_mm = step.F_mm;
    ts.target_estimate_mm = step.target_estimate_mm;
    for (int c = 0; c < static_cast<int>(step.cameras.size()); ++c) {
      const Exposure& e = rig.exposures().at(step.step).at(c);
      const controller::CameraResult& cam = r.cameras[c];
      StepCamera sc;
      sc.detected_px = step.cameras[c].pixel;
      sc.truth_px = e.truth_px;
      sc.truth_visible = e.centre_visible;
      // The final model's pixel for this step's F: the paper's "estimated results" of Figs 5-7.
      if (cam.valid()) sc.model_px = vision::project(cam.fit.C, step.F_mm);
      ts.cameras.push_back(sc);
    }
    t.steps.push_back(std::move(ts));
  }
  return t;
}

}  // namespace sm7::app
