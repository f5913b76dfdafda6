#include "app/rig/trial.hpp"

#include <chrono>
#include <exception>
#include <optional>
#include <string>

#include "app/infra/errors.hpp"
#include "app/rig/sim_rig.hpp"
#include "app/rig/sim_setup.hpp"
#include "controller/method_registry.hpp"
#include "controller/vision_control_loop.hpp"
#include "core/seeds.hpp"
#include "vision/camera_model.hpp"

namespace sm7::app {
Cell::Cell(const Scenario& scenario, RunOptions options)
    : scenario_(&scenario),
      options_(options),
      world_(std::make_unique<sim::World>(scene_spec_for(scenario))),
      renderer_(std::make_unique<sim::Renderer>(*world_)) {
  // --full-frames: every look drawn and exposed whole, as before kept frames.
  if (!options_.full_frames) renderer_->keep_frames(kCellFrameMemoBytes);
}

bool Cell::take(const Scenario& next) {
  const sim::SceneSpec scene = scene_spec_for(next);
  if (!sim::same_structure(world_->spec(), scene)) return false;
  world_->update(scene);
  scenario_ = &next;
  return true;
}

Cell& cell_for(std::unique_ptr<Cell>& slot, const Scenario& scenario, RunOptions options) {
  if (!(slot && slot->options() == options && slot->take(scenario))) {
    slot.reset();
    slot = std::make_unique<Cell>(scenario, options);
  }
  return *slot;
}

std::uint64_t trial_seed(const Scenario& scenario, int trial) {
  return derive_seed(scenario.seed, {static_cast<std::uint64_t>(trial)});
}

namespace {

// Everything measured of one method's run: the loop's result, the rig's ground truth, the arm's
// counts (trajectory and method together).
TrialResult measured(const controller::LoopResult& r, const SimRig& rig, const Scenario& s,
                     int trial, std::uint64_t seed, int unsettled_moves, double sim_time_s) {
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
  t.unsettled_moves = unsettled_moves;
  t.simulated_time_s = sim_time_s;
  t.extra_moves = static_cast<int>(r.calibration.size() + r.refinements.size());
  for (const auto* looks : {&r.calibration, &r.refinements}) {
    for (const controller::StepRecord& look : *looks) {
      t.extra_frames += static_cast<int>(look.cameras.size());
    }
  }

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
    ts.step = step.look.index;
    ts.joints = step.encoders;
    ts.F_mm = step.F_mm;
    ts.target_estimate_mm = step.target_estimate_mm;
    for (int c = 0; c < static_cast<int>(step.cameras.size()); ++c) {
      const Exposure& e = rig.exposures().at(static_cast<size_t>(step.look.index)).at(c);
      const controller::CameraResult& cam = r.cameras[c];
      StepCamera sc;
      sc.detected_px = step.cameras[c].pixel;
      sc.truth_px = e.truth_px;
      sc.truth_visible = e.centre_visible;
      sc.truth_time_s = e.truth_time_s;
      sc.blur_px = e.blur_px;
      // The final model's pixel for this step's F: the paper's "estimated results" of Figs 5-7.
      if (cam.valid()) sc.model_px = vision::project(cam.fit.C, step.F_mm);
      ts.cameras.push_back(sc);
    }
    t.steps.push_back(std::move(ts));
  }
  return t;
}

// The loop's settings the scenario gives (the joint estimator's residual bound).
controller::LoopOptions loop_options(const Scenario& s) {
  controller::LoopOptions options;
  options.estimator.max_residual_px = s.max_residual_px;
  if (s.motion.continuous()) {
    controller::ContinuousMotion motion;
    motion.step_time_s = s.motion.step_time_ms / 1000.0;
    motion.compensate = s.motion.compensate;
    // The timing the user states of each camera (cameras[i].known.timing), never the simulated
    // camera's (cameras[i].timing); the loader refuses compensation without it.
    for (const controller::CameraKnowledge& k : camera_knowledge(s))
      motion.timing.push_back(k.timing.value_or(controller::StatedTiming{}));
    options.continuous = motion;
  }
  return options;
}

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// What one of a method's own calls threw: its message.
struct MethodThrew {
  std::string what;
};

// A method's call, its exception (whatever it is) turned into MethodThrew, so only what the method
// itself throws fails its trial; the simulator's failures stay the command's, and an interrupt that
// arrived during the call (Interrupted: Ctrl-C in a Python method) stops the run.
template <typename Call>
auto guarded(Call&& call) {
  try {
    return call();
  } catch (const Interrupted&) {
    throw;
  } catch (const std::exception& e) {
    throw MethodThrew{e.what()};
  } catch (...) {
    throw MethodThrew{"an exception that is not a std::exception"};
  }
}

// The method with every call guarded.
class GuardedMethod final : public controller::EstimationMethod {
 public:
  explicit GuardedMethod(std::unique_ptr<controller::EstimationMethod> method)
      : method_(std::move(method)) {}
  std::vector<controller::JointSet> calibration_moves(
      const std::vector<controller::JointSet>& plan,
      const controller::EstimationContext& context) override {
    return guarded([&] { return method_->calibration_moves(plan, context); });
  }
  controller::MethodEstimate estimate(const controller::MethodInput& input,
                                      const controller::EstimationContext& context) override {
    return guarded([&] { return method_->estimate(input, context); });
  }
  std::optional<controller::JointSet> refinement_move(
      const controller::MethodEstimate& estimate, const controller::JointSet& last_command,
      int round, const controller::EstimationContext& context) override {
    return guarded(
        [&] { return method_->refinement_move(estimate, last_command, round, context); });
  }

 private:
  std::unique_ptr<controller::EstimationMethod> method_;
};

}  // namespace

TrialResult run_trial(Cell& cell, int trial, StageTimes* times, FrameSink* frames) {
  return run_trial_methods(cell, trial, {cell.scenario().method}, times, frames).at(0);
}

std::vector<TrialResult> run_trial_methods(Cell& cell, int trial,
                                           const std::vector<controller::MethodChoice>& methods,
                                           StageTimes* times, FrameSink* frames,
                                           const MethodStarting& starting) {
  const ScopedTimer trial_timer(field(times, &StageTimes::trial_s));
  const Scenario& s = cell.scenario();
  const std::uint64_t seed = trial_seed(s, trial);
  const std::vector<controller::CameraKnowledge> cameras = camera_knowledge(s);
  cell.world().reset();
  sim::SimRobot robot(cell.world());
  // The trajectory's commands are the same in every trial, and so is each move's start: kept. A
  // method's moves follow its noisy estimates and are simulated.
  robot.keep_moves(&cell.moves());
  SimArm arm(robot);
  SimRig rig(cell.world(), cell.renderer(), s, seed, cell.options());
  if (s.motion.continuous()) arm.set_follow_tail_s(follow_tail_s(s)), rig.set_moving_arm(&arm);
  arm.set_stage_times(times);
  rig.set_stage_times(times);
  rig.set_frame_sink(frames);
  // Every method's timeline is its calibration looks (if it asks for any), the target look, the
  // trajectory, its refinement looks and its placement (controller/vision_control_loop.hpp). The
  // middle part is the same for every method and is made once: the target look and the
  // trajectory's moves and looks from the trial's start. A method's calibration looks are made
  // first on its own copy of the cell: from the trial's start (the MuJoCo data and the servo saved
  // here), with the cameras as they stand before the task (camera_poses.hpp) and seeds of their
  // own (seed_streams.hpp); the cell is then put back to that start, as if the robot were homed
  // exactly after calibrating, which is where the shared trajectory began. Then the method
  // estimates, refines and places from the state the trajectory left. Nothing a method does reaches
  // another's timeline, so its result does not depend on which methods run beside it.
  const sim::World::State start = cell.world().save_state();
  const sim::SimRobot robot_at_start = robot;
  const controller::TrajectoryObservations observed = [&] {
    const ScopedTimer timer(field(times, &StageTimes::loop_s));
    controller::VisionControlLoop loop(arm, rig, loop_options(s));
    return loop.observe(s.trajectory);  // the target look, then the trajectory
  }();
  const sim::World::State after_trajectory = cell.world().save_state();

  std::vector<TrialResult> results;
  for (std::size_t m = 0; m < methods.size(); ++m) {
    const controller::MethodChoice& choice = methods[m];
    if (starting) starting(m);
    try {
      const auto start_time = std::chrono::steady_clock::now();
      const auto method = std::make_unique<GuardedMethod>(
          guarded([&] { return controller::make_method(choice, cameras); }));
      controller::LoopOptions options = loop_options(s);
      options.method = method.get();
      // Its calibration: the same in every trial (from the same start, to the same poses), so its
      // moves are kept like the trajectory's.
      cell.world().restore_state(start);
      sim::SimRobot calibration_robot = robot_at_start;
      calibration_robot.keep_moves(&cell.moves());
      SimArm calibration_arm(calibration_robot);
      calibration_arm.set_stage_times(times);
      const controller::CalibrationObservations calibration = [&] {
        const ScopedTimer timer(field(times, &StageTimes::loop_s));
        return controller::VisionControlLoop(calibration_arm, rig, options).calibrate(s.trajectory);
      }();
      cell.world().restore_state(after_trajectory);
      sim::SimRobot method_robot = robot;  // the servo's state after the trajectory
      method_robot.keep_moves(nullptr);
      SimArm method_arm(method_robot);
      method_arm.set_stage_times(times);
      controller::VisionControlLoop loop(method_arm, rig, options);
      const controller::LoopResult r = [&] {
        const ScopedTimer timer(field(times, &StageTimes::loop_s));
        return loop.finish(calibration, observed);
      }();
      TrialResult t = measured(
          r, rig, s, trial, seed,
          arm.unsettled_moves() + calibration_arm.unsettled_moves() + method_arm.unsettled_moves(),
          arm.sim_time_s() + calibration_arm.sim_time_s() + method_arm.sim_time_s());
      t.method = choice.text();
      t.method_wall_s = seconds_since(start_time);
      results.push_back(std::move(t));
    } catch (const MethodThrew& e) {
      results.push_back(method_failed_trial(s, trial, choice, method_threw(choice, e.what)));
    }
  }
  return results;
}

TrialResult method_failed_trial(const Scenario& scenario, int trial,
                                const controller::MethodChoice& method, std::string message) {
  TrialResult t;
  t.method = method.text();
  t.trial = trial;
  t.seed = trial_seed(scenario, trial);
  t.status = controller::LoopStatus::kMethodFailed;
  t.message = std::move(message);
  t.target_mm = scenario.target_mm;
  return t;
}

std::string method_threw(const controller::MethodChoice& method, const std::string& what) {
  return "method '" + method.text() + "' threw: " + what;
}

std::string method_crashed(const controller::MethodChoice& method, const std::string& how) {
  return "method '" + method.text() + "' crashed: " + how;
}

}  // namespace sm7::app
