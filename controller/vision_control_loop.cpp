#include "controller/vision_control_loop.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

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
    : robot_(robot), rig_(rig), options_(std::move(options)) {}

LoopResult VisionControlLoop::run(const std::vector<JointSet>& trajectory) {
  return run(trajectory, rig_.observe_target());
}

LoopResult VisionControlLoop::run(const std::vector<JointSet>& trajectory,
                                  const std::vector<Observation>& target_px) {
  return finish(observe(trajectory, target_px));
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
  result.cameras.resize(static_cast<size_t>(n_cams));
  for (int q = 0; q < n_cams; ++q) {
    CameraResult& cam = result.cameras[static_cast<size_t>(q)];
    cam.name = rig_.camera_name(q);
    // A non-finite target pixel counts as not seen.
    const Observation& t = target_px[static_cast<size_t>(q)];
    if (t && t->allFinite()) cam.target_px = t;
  }
  observed.stopped = true;
  // Nothing moves unless every step is finite and inside the limits.
  if (trajectory.empty()) {
    result.status = LoopStatus::kEmptyTrajectory;
    result.message = "the trajectory has no steps";
    return observed;
  }
  for (size_t i = 0; i < trajectory.size(); ++i) {
    if (!finite(trajectory[i]) || !options_.limits.contains(trajectory[i])) {
      result.status = LoopStatus::kTrajectoryOutsideLimits;
      result.message = "trajectory step " + std::to_string(i) +
                       " is not finite or outside the joint limits; nothing was commanded";
      return observed;
    }
  }

  observed.samples.resize(static_cast<size_t>(n_cams));
  for (size_t i = 0; i < trajectory.size(); ++i) {
    StepRecord rec;
    rec.step = static_cast<int>(i);
    rec.commanded = trajectory[i];
    rec.encoders = robot_.move_to(rec.commanded);
    if (!finite(rec.encoders)) {
      result.steps.push_back(rec);
      result.status = LoopStatus::kNonFiniteEncoders;
      result.message = "the encoders read NaN/inf at step " + std::to_string(i);
      return observed;
    }
    rec.F_mm = forward_kinematics(rec.encoders, options_.geometry);  // (1)
    const std::vector<Observation> obs = rig_.observe_tool(rec.step);
    if (static_cast<int>(obs.size()) != n_cams) {
      throw std::runtime_error("CameraRig::observe_tool returned " + std::to_string(obs.size()) +
                               " observations for " + std::to_string(n_cams) + " cameras");
    }
    rec.cameras.resize(static_cast<size_t>(n_cams));
    for (size_t q = 0; q < static_cast<size_t>(n_cams); ++q) {
      CameraStep& cs = rec.cameras[q];
      CameraResult& cam = result.cameras[q];
      if (obs[q] && obs[q]->allFinite()) {
        cs.pixel = obs[q];
        observed.samples[q].push_back({rec.step, false, rec.F_mm, *obs[q]});
      } else {
        cam.missing_steps.push_back(rec.step);
      }
      cam.samples_used = static_cast<int>(observed.samples[q].size());
      cs.samples = cam.samples_used;
    }
    result.steps.push_back(std::move(rec));
  }
  observed.stopped = false;
  return observed;
}

LoopResult VisionControlLoop::finish(const TrajectoryObservations& observed) {
  LoopResult result = observed.result;
  const EstimationContext context = context_of(options_);
  OrthographicMethod paper({}, {});
  EstimationMethod& method = options_.method ? *options_.method : paper;
  const size_t n_cams = result.cameras.size();
  std::vector<Observation> target(n_cams);
  for (size_t q = 0; q < n_cams; ++q) target[q] = result.cameras[q].target_px;

  // (4)-(7) after every step: the samples so far, from the step's pose with θ4 commanded.
  std::vector<std::vector<MethodSample>> samples(n_cams);
  std::vector<size_t> taken(n_cams, 0);
  for (StepRecord& rec : result.steps) {
    if (rec.cameras.empty()) break;  // the step whose encoders were not finite
    for (size_t q = 0; q < n_cams && !observed.samples.empty(); ++q) {
      const auto& all = observed.samples[q];
      while (taken[q] < all.size() && all[taken[q]].step <= rec.step) {
        samples[q].push_back(all[taken[q]++]);
      }
    }
    JointSet initial = rec.encoders;
    initial.theta4_rad = rec.commanded.theta4_rad;
    record(method.estimate({samples, target, initial}, context), rec, result.cameras,
           options_.geometry);
  }
  if (observed.stopped) return result;

  const int n_steps = static_cast<int>(result.steps.size());
  const StepRecord& last = result.steps.back();
  std::optional<JointEstimate> estimate = last.target_estimate;
  // The method's refinement looks: each a move through the robot and a look by every camera.
  MethodEstimate latest;
  latest.target = estimate;
  for (size_t q = 0; q < n_cams; ++q) latest.fits.push_back(result.cameras[q].fit);
  JointSet last_command = last.commanded;
  for (int round = 0;; ++round) {
    const std::optional<JointSet> look = method.refinement_move(latest, last_command, round, context);
    if (!look) break;
    StepRecord rec;
    rec.step = (method.calibration_looks() ? kCalibrationLookStep : n_steps) + round;
    rec.commanded = *look;
    rec.encoders = robot_.move_to(rec.commanded);
    last_command = rec.commanded;
    if (!finite(rec.encoders)) {
      result.refinements.push_back(rec);
      result.status = LoopStatus::kNonFiniteEncoders;
      result.message = "the encoders read NaN/inf at refinement look " + std::to_string(round);
      return result;
    }
    rec.F_mm = forward_kinematics(rec.encoders, options_.geometry);  // (1)
    const std::vector<Observation> obs = rig_.observe_tool(rec.step);
    if (obs.size() != n_cams) {
      throw std::runtime_error("CameraRig::observe_tool returned " + std::to_string(obs.size()) +
                               " observations for " + std::to_string(n_cams) + " cameras");
    }
    rec.cameras.resize(n_cams);
    for (size_t q = 0; q < n_cams; ++q) {
      rec.cameras[q].pixel = obs[q] && obs[q]->allFinite() ? obs[q] : std::nullopt;
      if (rec.cameras[q].pixel) samples[q].push_back({rec.step, true, rec.F_mm, *obs[q]});
      rec.cameras[q].samples = static_cast<int>(samples[q].size());
    }
    JointSet initial = rec.encoders;
    initial.theta4_rad = rec.commanded.theta4_rad;
    latest = method.estimate({samples, target, initial}, context);
    record(latest, rec, result.cameras, options_.geometry);
    estimate = latest.target;
    result.refinements.push_back(std::move(rec));
  }

  // The final estimate is the method's last (after the trajectory: the last step's).
  if (!estimate) {
    int usable = 0;
    for (size_t q = 0; q < n_cams; ++q) usable += result.cameras[q].valid() && target[q] ? 1 : 0;
    std::ostringstream m;
    m << usable << " camera(s) with a valid model and a target observation, "
      << context.min_cameras << " needed; no final command sent";
    result.status = LoopStatus::kTooFewCameras;
    result.message = m.str();
    return result;
  }
  result.final_estimate = estimate;
  if (!result.final_estimate->ok()) {
    result.status = LoopStatus::kEstimatorFailed;
    result.message = std::string("joint estimator: ") + to_string(result.final_estimate->status) +
                     "; no final command sent";
    return result;
  }
  JointSet command = result.final_estimate->joints;
  command.theta4_rad = last.commanded.theta4_rad;  // θ4 cannot move P: held
  result.final_command = command;
  result.final_encoders = robot_.move_to(command);
  if (!finite(*result.final_encoders)) {
    result.status = LoopStatus::kNonFiniteEncoders;
    result.message = "the encoders read NaN/inf after the final command";
    return result;
  }
  result.final_mm = forward_kinematics(*result.final_encoders, options_.geometry);  // (1)
  result.status = LoopStatus::kPlaced;
  return result;
}

}  // namespace sm7::controller
