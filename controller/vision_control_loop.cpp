#include "controller/vision_control_loop.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "controller/orthographic_method.hpp"

namespace sm7::controller {

const char* to_string(LoopStatus s) {
  switch (s) {
    case LoopStatus::kPlaced:
      return "placed";
    case LoopStatus::kEmptyTrajectory:
      return "empty_trajectory";
    case LoopStatus::kTrajectoryOutsideLimits:
      return "trajectory_outside_limits";
    case LoopStatus::kNonFiniteEncoders:
      return "non_finite_encoders";
    case LoopStatus::kTooFewCameras:
      return "too_few_cameras";
    case LoopStatus::kEstimatorFailed:
      return "estimator_failed";
    case LoopStatus::kMethodFailed:
      return "method_failed";
  }
  return "unknown";
}

// Equation (9).
double placement_error_rms_mm(const Eigen::Vector3d& final_mm, const Eigen::Vector3d& target_mm) {
  return std::sqrt((final_mm - target_mm).squaredNorm() / 3.0);
}

double placement_error_euclidean_mm(const Eigen::Vector3d& final_mm,
                                    const Eigen::Vector3d& target_mm) {
  return (final_mm - target_mm).norm();
}

namespace {

bool finite(const JointSet& q) {
  return std::isfinite(q.theta1_rad) && std::isfinite(q.theta2_rad) && std::isfinite(q.d3_mm) &&
         std::isfinite(q.theta4_rad);
}

// Why a planned trajectory moves nothing, or nullopt: every step finite and inside the limits.
std::optional<std::pair<LoopStatus, std::string>> plan_problem(const std::vector<JointSet>& plan,
                                                               const JointLimits& limits) {
  if (plan.empty()) return std::pair{LoopStatus::kEmptyTrajectory, "the trajectory has no steps"};
  for (size_t i = 0; i < plan.size(); ++i) {
    if (!finite(plan[i]) || !limits.contains(plan[i])) {
      return std::pair{LoopStatus::kTrajectoryOutsideLimits,
                       "trajectory step " + std::to_string(i) +
                           " is not finite or outside the joint limits; nothing was commanded"};
    }
  }
  return std::nullopt;
}

// The samples a look gave, one per camera that saw the tool.
void add_samples(const StepRecord& rec, std::vector<std::vector<MethodSample>>& samples) {
  for (size_t q = 0; q < rec.cameras.size(); ++q) {
    const CameraStep& cs = rec.cameras[q];
    if (cs.pixel) {
      samples[q].push_back(
          {rec.look, cs.F_mm.value_or(rec.F_mm), *cs.pixel, cs.frame_time_s, cs.encoders_time_s});
    }
  }
}

EstimationContext context_of(const LoopOptions& o) {
  return {o.geometry, o.limits, o.fit, o.estimator, std::max(2, o.min_cameras)};  // (6), (7): two
}

// Copies a method's estimate into the step's record and the cameras' final fits.
void record(const MethodEstimate& e, StepRecord& rec, std::vector<CameraResult>& cameras,
            const SM7Geometry& geometry) {
  for (size_t q = 0; q < cameras.size() && q < e.fits.size(); ++q) {
    cameras[q].fit = e.fits[q];
    if (q >= rec.cameras.size()) continue;
    CameraStep& cs = rec.cameras[q];
    cs.fit_status = e.fits[q].status;
    if (e.fits[q].ok()) {
      cs.C = e.fits[q].C;
      cs.fit_rms_px = e.fits[q].rms_px;
    }
  }
  rec.target_estimate = e.target;
  if (e.target && e.target->ok()) {
    rec.target_estimate_mm = forward_kinematics(e.target->joints, geometry);
  }
}

}  // namespace

VisionControlLoop::VisionControlLoop(Robot& robot, CameraRig& rig, LoopOptions options)
    : robot_(robot), rig_(rig), options_(std::move(options)) {
  if (!options_.method)
    paper_ = std::make_unique<OrthographicMethod>(OrthographicMethodOptions{},
                                                  std::vector<CameraKnowledge>{});
  method_ = options_.method ? options_.method : paper_.get();
}

LoopResult VisionControlLoop::run(const std::vector<JointSet>& trajectory) {
  const CalibrationObservations calibration = calibrate(trajectory);
  if (calibration.stopped) return finish(calibration, {});
  return finish(calibration, observe(trajectory));
}

LoopResult VisionControlLoop::run(const std::vector<JointSet>& trajectory,
                                  const std::vector<Observation>& target_px) {
  const CalibrationObservations calibration = calibrate(trajectory);
  if (calibration.stopped) return finish(calibration, {});
  return finish(calibration, observe(trajectory, target_px));
}

std::vector<Observation> VisionControlLoop::frames(const Look& look) {
  std::vector<Observation> obs = rig_.look(look);
  if (static_cast<int>(obs.size()) != rig_.camera_count()) {
    throw std::runtime_error("CameraRig::look returned " + std::to_string(obs.size()) +
                             " observations for " + std::to_string(rig_.camera_count()) +
                             " cameras");
  }
  return obs;
}

bool VisionControlLoop::look(const Look& look, const JointSet& command, StepRecord& rec) {
  rec.look = look;
  rec.commanded = command;
  rec.encoders = robot_.move_to(rec.commanded);
  if (!finite(rec.encoders)) return false;
  rec.F_mm = forward_kinematics(rec.encoders, options_.geometry);  // (1)
  const std::vector<Observation> obs = frames(look);
  rec.cameras.resize(obs.size());
  for (size_t q = 0; q < obs.size(); ++q) {
    if (obs[q] && obs[q]->allFinite()) rec.cameras[q].pixel = obs[q];
  }
  return true;
}

bool VisionControlLoop::look_moving(const Look& look, const JointSet& command, double t_s,
                                    StepRecord& rec) {
  const ContinuousMotion& motion = *options_.continuous;
  rec.look = look;
  rec.commanded = command;
  const std::optional<JointSet> reported = robot_.reported_encoders_at(t_s);
  if (!reported) throw std::logic_error("the robot reports no encoders of the path it followed");
  rec.encoders = *reported;
  if (!finite(rec.encoders)) return false;
  rec.F_mm = forward_kinematics(rec.encoders, options_.geometry);  // (1)
  const std::vector<Observation> obs = frames(look);
  const std::vector<FrameTime> times = rig_.frame_times();
  if (times.size() != obs.size()) {
    throw std::runtime_error("CameraRig::frame_times gave " + std::to_string(times.size()) +
                             " times for " + std::to_string(obs.size()) +
                             " frames of a look "
                             "while moving");
  }
  rec.cameras.resize(obs.size());
  for (size_t q = 0; q < obs.size(); ++q) {
    if (!obs[q] || !obs[q]->allFinite()) continue;
    CameraStep& cs = rec.cameras[q];
    cs.frame_time_s = times[q].stamp_s;
    std::optional<JointSet> encoders = times[q].encoders;
    cs.encoders_time_s = times[q].encoders_s;
    if (motion.compensate) {
      // The middle of the detected pixel's row's exposure, from the stamp and the stated timing.
      const StatedTiming t = q < motion.timing.size() ? motion.timing[q] : StatedTiming{};
      const double row = std::max(0.0, (*obs[q]).y());
      const double mid_s =
          times[q].stamp_s +
          (-t.latency_ms + row * t.line_time_us / 1000.0 + 0.5 * t.exposure_ms) / 1000.0;
      encoders = robot_.reported_encoders_at(mid_s);
      cs.encoders_time_s = mid_s;
    }
    if (!encoders || !finite(*encoders)) continue;  // nothing to pair the pixel with: not seen
    cs.pixel = obs[q];
    cs.F_mm = forward_kinematics(*encoders, options_.geometry);  // (1)
  }
  return true;
}

std::vector<CameraResult> VisionControlLoop::cameras(
    const std::vector<Observation>& target_px) const {
  std::vector<CameraResult> out(static_cast<size_t>(rig_.camera_count()));
  for (size_t q = 0; q < out.size(); ++q) {
    out[q].name = rig_.camera_name(static_cast<int>(q));
    // A non-finite target pixel counts as not seen.
    if (q < target_px.size() && target_px[q] && target_px[q]->allFinite()) {
      out[q].target_px = target_px[q];
    }
  }
  return out;
}

CalibrationObservations VisionControlLoop::calibrate(const std::vector<JointSet>& plan) {
  CalibrationObservations calibration;
  calibration.samples.resize(static_cast<size_t>(rig_.camera_count()));
  // A plan that moves nothing moves nothing for the calibration either (observe() says why).
  if (plan_problem(plan, options_.limits)) return calibration;
  const std::vector<JointSet> poses = method_->calibration_moves(plan, context_of(options_));
  for (size_t i = 0; i < poses.size(); ++i) {
    const int index = static_cast<int>(i);
    if (!finite(poses[i]) || !options_.limits.contains(poses[i])) {
      calibration.stopped = LoopStatus::kTrajectoryOutsideLimits;
      calibration.message = "calibration pose " + std::to_string(i) +
                            " is not finite or outside the joint limits; the task was not started";
      return calibration;
    }
    StepRecord rec;
    const bool moved = look(Look::calibration(index), poses[i], rec);
    calibration.looks.push_back(rec);
    if (!moved) {
      calibration.stopped = LoopStatus::kNonFiniteEncoders;
      calibration.message = "the encoders read NaN/inf at calibration look " + std::to_string(i);
      return calibration;
    }
    add_samples(rec, calibration.samples);
    for (size_t q = 0; q < rec.cameras.size(); ++q) {
      calibration.looks.back().cameras[q].samples = static_cast<int>(calibration.samples[q].size());
    }
  }
  return calibration;
}

TrajectoryObservations VisionControlLoop::observe(const std::vector<JointSet>& trajectory) {
  // The target look: at the task's start, before its first move.
  return observe(trajectory, frames(Look::target()));
}

TrajectoryObservations VisionControlLoop::observe(const std::vector<JointSet>& trajectory,
                                                  const std::vector<Observation>& target_px) {
  const int n_cams = rig_.camera_count();
  if (static_cast<int>(target_px.size()) != n_cams) {
    throw std::invalid_argument("VisionControlLoop::run: " + std::to_string(target_px.size()) +
                                " target observations for " + std::to_string(n_cams) + " cameras");
  }
  TrajectoryObservations observed;
  LoopResult& result = observed.result;
  result.cameras = cameras(target_px);
  observed.stopped = true;
  // Nothing moves unless every step is finite and inside the limits.
  if (const auto problem = plan_problem(trajectory, options_.limits)) {
    result.status = problem->first;
    result.message = problem->second;
    return observed;
  }

  observed.samples.resize(static_cast<size_t>(n_cams));
  // Looking while moving: the whole path is set going first, each step's look then made of it.
  if (options_.continuous) robot_.follow(trajectory, options_.continuous->step_time_s);
  for (size_t i = 0; i < trajectory.size(); ++i) {
    StepRecord rec;
    const Look step = Look::trajectory(static_cast<int>(i));
    const bool moved =
        options_.continuous
            ? look_moving(step, trajectory[i],
                          options_.continuous->step_time_s * static_cast<double>(i), rec)
            : look(step, trajectory[i], rec);
    if (!moved) {
      result.steps.push_back(rec);
      result.status = LoopStatus::kNonFiniteEncoders;
      result.message = "the encoders read NaN/inf at step " + std::to_string(i);
      return observed;
    }
    add_samples(rec, observed.samples);
    for (size_t q = 0; q < static_cast<size_t>(n_cams); ++q) {
      CameraResult& cam = result.cameras[q];
      if (!rec.cameras[q].pixel) cam.missing_steps.push_back(rec.look.index);
      cam.samples_used = static_cast<int>(observed.samples[q].size());
      rec.cameras[q].samples = cam.samples_used;
    }
    result.steps.push_back(std::move(rec));
  }
  observed.stopped = false;
  return observed;
}

void VisionControlLoop::replay(LoopResult& result, const TrajectoryObservations& observed,
                               std::vector<std::vector<MethodSample>>& samples) {
  const EstimationContext context = context_of(options_);
  std::vector<Observation> target(result.cameras.size());
  for (size_t q = 0; q < target.size(); ++q) target[q] = result.cameras[q].target_px;
  // (4)-(7) after every step: the samples so far, from the step's pose with θ4 commanded.
  std::vector<size_t> taken(samples.size(), 0);
  for (StepRecord& rec : result.steps) {
    if (rec.cameras.empty()) break;  // the step whose encoders were not finite
    for (size_t q = 0; q < samples.size() && q < observed.samples.size(); ++q) {
      const auto& all = observed.samples[q];
      while (taken[q] < all.size() && all[taken[q]].look <= rec.look) {
        samples[q].push_back(all[taken[q]++]);
      }
    }
    JointSet initial = rec.encoders;
    initial.theta4_rad = rec.commanded.theta4_rad;
    record(method_->estimate({samples, target, initial}, context), rec, result.cameras,
           options_.geometry);
  }
}

bool VisionControlLoop::refine(LoopResult& result, std::vector<std::vector<MethodSample>>& samples,
                               std::optional<JointEstimate>& estimate) {
  const EstimationContext context = context_of(options_);
  const size_t n_cams = result.cameras.size();
  std::vector<Observation> target(n_cams);
  for (size_t q = 0; q < n_cams; ++q) target[q] = result.cameras[q].target_px;
  MethodEstimate latest;
  latest.target = estimate;
  for (size_t q = 0; q < n_cams; ++q) latest.fits.push_back(result.cameras[q].fit);
  JointSet last_command = result.steps.back().commanded;
  for (int round = 0;; ++round) {
    const std::optional<JointSet> move =
        method_->refinement_move(latest, last_command, round, context);
    if (!move) return true;
    StepRecord rec;
    last_command = *move;
    if (!look(Look::refinement(round), *move, rec)) {
      result.refinements.push_back(rec);
      result.status = LoopStatus::kNonFiniteEncoders;
      result.message = "the encoders read NaN/inf at refinement look " + std::to_string(round);
      return false;
    }
    add_samples(rec, samples);
    for (size_t q = 0; q < n_cams; ++q)
      rec.cameras[q].samples = static_cast<int>(samples[q].size());
    JointSet initial = rec.encoders;
    initial.theta4_rad = rec.commanded.theta4_rad;
    latest = method_->estimate({samples, target, initial}, context);
    record(latest, rec, result.cameras, options_.geometry);
    estimate = latest.target;
    result.refinements.push_back(std::move(rec));
  }
}

void VisionControlLoop::place(LoopResult& result, const std::optional<JointEstimate>& estimate) {
  if (!estimate) {
    int usable = 0;
    for (const CameraResult& c : result.cameras) usable += c.valid() && c.target_px ? 1 : 0;
    std::ostringstream m;
    m << usable << " camera(s) with a valid model and a target observation, "
      << context_of(options_).min_cameras << " needed; no final command sent";
    result.status = LoopStatus::kTooFewCameras;
    result.message = m.str();
    return;
  }
  result.final_estimate = estimate;
  if (!result.final_estimate->ok()) {
    result.status = LoopStatus::kEstimatorFailed;
    result.message = std::string("joint estimator: ") + to_string(result.final_estimate->status) +
                     "; no final command sent";
    return;
  }
  JointSet command = result.final_estimate->joints;
  command.theta4_rad = result.steps.back().commanded.theta4_rad;  // θ4 cannot move P: held
  result.final_command = command;
  result.final_encoders = robot_.move_to(command);
  if (!finite(*result.final_encoders)) {
    result.status = LoopStatus::kNonFiniteEncoders;
    result.message = "the encoders read NaN/inf after the final command";
    return;
  }
  result.final_mm = forward_kinematics(*result.final_encoders, options_.geometry);  // (1)
  result.status = LoopStatus::kPlaced;
}

LoopResult VisionControlLoop::finish(const CalibrationObservations& calibration,
                                     const TrajectoryObservations& observed) {
  LoopResult result = observed.result;
  result.calibration = calibration.looks;
  if (calibration.stopped) {
    // The timeline stopped before the target look: nothing of the task happened.
    result.steps.clear();
    result.cameras = cameras({});
    result.status = *calibration.stopped;
    result.message = calibration.message;
    return result;
  }
  std::vector<std::vector<MethodSample>> samples = calibration.samples;
  samples.resize(result.cameras.size());
  replay(result, observed, samples);
  if (observed.stopped) return result;
  // The final estimate is the method's last: the last step's, or its last refinement look's.
  std::optional<JointEstimate> estimate = result.steps.back().target_estimate;
  if (!refine(result, samples, estimate)) return result;
  place(result, estimate);
  return result;
}

}  // namespace sm7::controller
