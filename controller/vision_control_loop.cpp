#include "controller/vision_control_loop.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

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

// The valid models (converged fits) and how many of them have a target observation.
std::vector<std::optional<vision::CameraParams>> valid_models(
    const std::vector<CameraResult>& cameras, const std::vector<Observation>& target_px,
    int& usable) {
  std::vector<std::optional<vision::CameraParams>> models(cameras.size());
  usable = 0;
  for (size_t q = 0; q < cameras.size(); ++q) {
    if (!cameras[q].valid()) continue;
    models[q] = cameras[q].fit.C;
    if (target_px[q]) ++usable;
  }
  return models;
}

}  // namespace

VisionControlLoop::VisionControlLoop(Robot& robot, CameraRig& rig, LoopOptions options)
    : robot_(robot), rig_(rig), options_(std::move(options)) {}

LoopResult VisionControlLoop::run(const std::vector<JointSet>& trajectory) {
  return run(trajectory, rig_.observe_target());
}

LoopResult VisionControlLoop::run(const std::vector<JointSet>& trajectory,
                                  const std::vector<Observation>& target_px) {
  const int n_cams = rig_.camera_count();
  if (static_cast<int>(target_px.size()) != n_cams) {
    throw std::invalid_argument("VisionControlLoop::run: " + std::to_string(target_px.size()) +
                                " target observations for " + std::to_string(n_cams) + " cameras");
  }
  const int min_cameras = std::max(2, options_.min_cameras);  // (6), (7) need two cameras
  LoopResult result;
  result.cameras.resize(static_cast<size_t>(n_cams));
  for (int q = 0; q < n_cams; ++q) {
    CameraResult& cam = result.cameras[static_cast<size_t>(q)];
    cam.name = rig_.camera_name(q);
    // A non-finite target pixel counts as not seen.
    const Observation& t = target_px[static_cast<size_t>(q)];
    if (t && t->allFinite()) cam.target_px = t;
  }
  std::vector<Observation> target(static_cast<size_t>(n_cams));
  for (int q = 0; q < n_cams; ++q) target[static_cast<size_t>(q)] = result.cameras[q].target_px;

  // Nothing moves unless every step is finite and inside the limits.
  if (trajectory.empty()) {
    result.status = LoopStatus::kEmptyTrajectory;
    result.message = "the trajectory has no steps";
    return result;
  }
  for (size_t i = 0; i < trajectory.size(); ++i) {
    if (!finite(trajectory[i]) || !options_.limits.contains(trajectory[i])) {
      result.status = LoopStatus::kTrajectoryOutsideLimits;
      result.message = "trajectory step " + std::to_string(i) +
                       " is not finite or outside the joint limits; nothing was commanded";
      return result;
    }
  }

  std::vector<std::vector<vision::Sample>> samples(static_cast<size_t>(n_cams));
  for (size_t i = 0; i < trajectory.size(); ++i) {
    StepRecord rec;
    rec.step = static_cast<int>(i);
    rec.commanded = trajectory[i];
    rec.encoders = robot_.move_to(rec.commanded);
    if (!finite(rec.encoders)) {
      result.steps.push_back(rec);
      result.status = LoopStatus::kNonFiniteEncoders;
      result.message = "the encoders read NaN/inf at step " + std::to_string(i);
      return result;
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
        samples[q].push_back({rec.F_mm, *obs[q], 1.0});
      } else {
        cam.missing_steps.push_back(rec.step);
      }
      cam.samples_used = static_cast<int>(samples[q].size());
      cs.samples = cam.samples_used;
      // (4), (5): re-fit from all samples so far; the fit's status says whether they suffice.
      if (samples[q].size() >= 3) cam.fit = vision::fit_camera(samples[q], options_.fit);
      cs.fit_status = cam.fit.status;
      if (cam.fit.ok()) {
        cs.C = cam.fit.C;
        cs.fit_rms_px = cam.fit.rms_px;
      }
    }
    // (6), (7): the target estimate with the models so far, from the current pose, θ4 commanded.
    int usable = 0;
    const auto models = valid_models(result.cameras, target, usable);
    if (usable >= min_cameras) {
      JointSet initial = rec.encoders;
      initial.theta4_rad = rec.commanded.theta4_rad;
      rec.target_estimate = estimate_joints(models, target, initial, options_.estimator,
                                            options_.geometry, options_.limits);
      if (rec.target_estimate->ok()) {
        rec.target_estimate_mm = forward_kinematics(rec.target_estimate->joints, options_.geometry);
      }
    }
    result.steps.push_back(std::move(rec));
  }

  // The final estimate is the last step's (same models, same initial guess).
  const StepRecord& last = result.steps.back();
  if (!last.target_estimate) {
    int usable = 0;
    valid_models(result.cameras, target, usable);
    std::ostringstream m;
    m << usable << " camera(s) with a valid model and a target observation, " << min_cameras
      << " needed; no final command sent";
    result.status = LoopStatus::kTooFewCameras;
    result.message = m.str();
    return result;
  }
  result.final_estimate = last.target_estimate;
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
