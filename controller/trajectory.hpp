#pragma once
// The robot's movement steps toward the target (the paper: 21 steps of an arbitrary trajectory).
//
// Scheme: linear interpolation in JOINT space from the start joint set to the approach joint set,
// which inverse kinematics gives for the approach point with the start's tool yaw and elbow. Why
// joint space: (a) a straight Cartesian line puts every sample F on one line, and the six-parameter
// fit (4), (5) is degenerate for collinear F; the joint-space path of a SCARA is a curve in space;
// (b) the limits are a box, so every step between two in-limit end points is in the limits; (c)
// θ1+θ2+θ4 is linear in the steps and equal at both ends, so the tool yaw is constant and the tag
// keeps facing the cameras.
#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "controller/sm7_kinematics.hpp"

namespace sm7::controller {

enum class TrajectoryStatus {
  kOk,
  kTooFewSteps,          // steps < 2
  kNonFiniteInput,       // NaN/inf in the start, the approach point or a joint set
  kApproachUnreachable,  // no in-limit IK solution for the approach point with this elbow and yaw
  kOutsideLimits,        // a step lies outside the joint limits (bad_step says which)
};
const char* to_string(TrajectoryStatus s);

struct TrajectoryOptions {
  int steps = 21;              // including the start (step 0) and the approach (last step)
  std::optional<Elbow> elbow;  // of the approach solution; default: the start's elbow
};

struct Trajectory {
  TrajectoryStatus status = TrajectoryStatus::kOk;
  std::vector<JointSet> steps;  // empty unless ok()
  int bad_step = -1;            // the first step outside the limits, for kOutsideLimits
  std::string message;          // what went wrong, with values
  bool ok() const { return status == TrajectoryStatus::kOk; }
};

// `steps` joint sets from start to the IK solution for approach_mm (see the scheme above).
Trajectory make_trajectory(const JointSet& start, const Eigen::Vector3d& approach_mm,
                           const TrajectoryOptions& options = {}, const SM7Geometry& geometry = {},
                           const JointLimits& limits = sm7_joint_limits());

// `steps` joint sets linearly interpolated from start to end (both included).
Trajectory interpolate_joints(const JointSet& start, const JointSet& end, int steps = 21,
                              const JointLimits& limits = sm7_joint_limits());

// Explicit joint sets, validated against the limits.
Trajectory from_joint_sets(std::vector<JointSet> steps,
                           const JointLimits& limits = sm7_joint_limits());

}  // namespace sm7::controller
