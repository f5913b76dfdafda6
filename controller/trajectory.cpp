#include "controller/trajectory.hpp"

#include <cmath>
#include <numbers>
#include <sstream>

namespace sm7::controller {

const char* to_string(TrajectoryStatus s) {
  switch (s) {
    case TrajectoryStatus::kOk:
      return "ok";
    case TrajectoryStatus::kTooFewSteps:
      return "too_few_steps";
    case TrajectoryStatus::kNonFiniteInput:
      return "non_finite_input";
    case TrajectoryStatus::kApproachUnreachable:
      return "approach_unreachable";
    case TrajectoryStatus::kOutsideLimits:
      return "outside_limits";
  }
  return "unknown";
}

namespace {

bool finite(const JointSet& q) {
  return std::isfinite(q.theta1_rad) && std::isfinite(q.theta2_rad) && std::isfinite(q.d3_mm) &&
         std::isfinite(q.theta4_rad);
}

Trajectory failure(TrajectoryStatus s, std::string message, int bad_step = -1) {
  Trajectory t;
  t.status = s;
  t.bad_step = bad_step;
  t.message = std::move(message);
  return t;
}

}  // namespace

Trajectory from_joint_sets(std::vector<JointSet> steps, const JointLimits& limits) {
  if (steps.size() < 2) {
    return failure(TrajectoryStatus::kTooFewSteps,
                   "a trajectory needs >= 2 steps, got " + std::to_string(steps.size()));
  }
  for (size_t i = 0; i < steps.size(); ++i) {
    const JointSet& q = steps[i];
    if (!finite(q)) {
      return failure(TrajectoryStatus::kNonFiniteInput,
                     "step " + std::to_string(i) + " is not finite", static_cast<int>(i));
    }
    if (!limits.contains(q)) {
      std::ostringstream m;
      m << "step " << i << " outside the joint limits: theta1 " << q.theta1_rad << " rad, theta2 "
        << q.theta2_rad << " rad, d3 " << q.d3_mm << " mm, theta4 " << q.theta4_rad << " rad";
      return failure(TrajectoryStatus::kOutsideLimits, m.str(), static_cast<int>(i));
    }
  }
  Trajectory t;
  t.steps = std::move(steps);
  return t;
}

Trajectory interpolate_joints(const JointSet& start, const JointSet& end, int steps,
                              const JointLimits& limits) {
  if (steps < 2) {
    return failure(TrajectoryStatus::kTooFewSteps,
                   "a trajectory needs >= 2 steps, got " + std::to_string(steps));
  }
  std::vector<JointSet> out(static_cast<size_t>(steps));
  for (int i = 0; i < steps; ++i) {
    const double s = static_cast<double>(i) / static_cast<double>(steps - 1);
    auto lerp = [s](double a, double b) { return a + s * (b - a); };
    out[static_cast<size_t>(i)] = {
        lerp(start.theta1_rad, end.theta1_rad), lerp(start.theta2_rad, end.theta2_rad),
        lerp(start.d3_mm, end.d3_mm), lerp(start.theta4_rad, end.theta4_rad)};
  }
  out.back() = end;  // exact end point, no rounding
  return from_joint_sets(std::move(out), limits);
}

Trajectory make_trajectory(const JointSet& start, const Eigen::Vector3d& approach_mm,
                           const TrajectoryOptions& options, const SM7Geometry& geometry,
                           const JointLimits& limits) {
  if (!finite(start) || !approach_mm.allFinite()) {
    return failure(TrajectoryStatus::kNonFiniteInput, "start or approach point is not finite");
  }
  if (!limits.contains(start)) {
    return failure(TrajectoryStatus::kOutsideLimits, "the start joint set is outside the limits",
                   0);
  }
  const double yaw = tool_yaw_of(start);
  const Elbow elbow = options.elbow.value_or(elbow_of(start));
  auto end = inverse_kinematics(approach_mm, yaw, elbow, geometry, limits);
  if (!end) {
    std::ostringstream m;
    m << "no in-limit IK solution for the approach point (" << approach_mm.x() << ", "
      << approach_mm.y() << ", " << approach_mm.z() << ") mm with tool yaw " << yaw << " rad";
    return failure(TrajectoryStatus::kApproachUnreachable, m.str());
  }
  // θ4 without wrapping so θ1+θ2+θ4 stays exactly the start's yaw along the path; if that leaves
  // the θ4 range, the IK's wrapped value (same yaw modulo a turn) is used instead.
  const double theta4 = start.theta4_rad - (end->theta1_rad - start.theta1_rad) -
                        (end->theta2_rad - start.theta2_rad);
  if (theta4 >= limits.theta4_min_rad && theta4 <= limits.theta4_max_rad) end->theta4_rad = theta4;
  return interpolate_joints(start, *end, options.steps, limits);
}

}  // namespace sm7::controller
