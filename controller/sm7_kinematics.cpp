#include "controller/sm7_kinematics.hpp"

#include "core/units.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace sm7::controller {

namespace {}  // namespace

bool JointLimits::contains(const JointSet& q, double slack) const {
  return q.theta1_rad >= theta1_min_rad - slack && q.theta1_rad <= theta1_max_rad + slack &&
         q.theta2_rad >= theta2_min_rad - slack && q.theta2_rad <= theta2_max_rad + slack &&
         q.d3_mm >= d3_min_mm - slack && q.d3_mm <= d3_max_mm + slack &&
         q.theta4_rad >= theta4_min_rad - slack && q.theta4_rad <= theta4_max_rad + slack;
}

JointLimits sm7_joint_limits() {
  JointLimits l{};
  l.theta1_min_rad = -110.0 * kRadPerDeg;
  l.theta1_max_rad = 110.0 * kRadPerDeg;
  l.theta2_min_rad = -145.0 * kRadPerDeg;
  l.theta2_max_rad = 145.0 * kRadPerDeg;
  l.d3_min_mm = 0.0;
  l.d3_max_mm = 200.0;
  l.theta4_min_rad = -360.0 * kRadPerDeg;
  l.theta4_max_rad = 360.0 * kRadPerDeg;
  return l;
}

// Equation (1), corrected (see the header).
Eigen::Vector3d forward_kinematics(const JointSet& q, const SM7Geometry& g) {
  const double t12 = q.theta1_rad + q.theta2_rad;
  const double t124 = t12 + q.theta4_rad;
  const Eigen::Vector3d& P = g.P_mm;
  return {g.a1_mm * std::cos(q.theta1_rad) + g.a2_mm * std::cos(t12) + std::cos(t124) * P.x() -
              std::sin(t124) * P.y(),
          g.a1_mm * std::sin(q.theta1_rad) + g.a2_mm * std::sin(t12) + std::sin(t124) * P.x() +
              std::cos(t124) * P.y(),
          P.z() + g.d1_mm - q.d3_mm - g.d4_mm};
}

// Derivatives of equation (1); columns θ1, θ2, d3, θ4.
Eigen::Matrix<double, 3, 4> kinematic_jacobian(const JointSet& q, const SM7Geometry& g) {
  const double t12 = q.theta1_rad + q.theta2_rad;
  const double t124 = t12 + q.theta4_rad;
  const Eigen::Vector3d& P = g.P_mm;
  // d/dθ4 of the tool offset term; it also enters the θ1 and θ2 columns.
  const double tx = -std::sin(t124) * P.x() - std::cos(t124) * P.y();
  const double ty = std::cos(t124) * P.x() - std::sin(t124) * P.y();
  const double x2 = -g.a2_mm * std::sin(t12) + tx;
  const double y2 = g.a2_mm * std::cos(t12) + ty;
  Eigen::Matrix<double, 3, 4> J;
  J << -g.a1_mm * std::sin(q.theta1_rad) + x2, x2, 0.0, tx,  //
      g.a1_mm * std::cos(q.theta1_rad) + y2, y2, 0.0, ty,    //
      0.0, 0.0, -1.0, 0.0;
  return J;
}

Elbow elbow_of(const JointSet& q) {
  return q.theta2_rad >= 0.0 ? Elbow::kPositiveTheta2 : Elbow::kNegativeTheta2;
}

double tool_yaw_of(const JointSet& q) {
  return q.theta1_rad + q.theta2_rad + q.theta4_rad;
}

double wrap_angle_rad(double a) {
  const double two_pi = 2.0 * std::numbers::pi;
  double w = std::remainder(a, two_pi);  // [−π, π]
  if (w <= -std::numbers::pi) w += two_pi;
  return w;
}

std::optional<JointSet> inverse_kinematics(const Eigen::Vector3d& p_mm, double tool_yaw_rad,
                                           Elbow elbow, const SM7Geometry& g,
                                           const JointLimits& limits) {
  if (!p_mm.allFinite() || !std::isfinite(tool_yaw_rad)) return std::nullopt;
  // The wrist (joint-4 axis) in the plane: P minus the tool offset rotated by the yaw.
  const double c = std::cos(tool_yaw_rad), s = std::sin(tool_yaw_rad);
  const double wx = p_mm.x() - (c * g.P_mm.x() - s * g.P_mm.y());
  const double wy = p_mm.y() - (s * g.P_mm.x() + c * g.P_mm.y());
  // Law of cosines for θ2; a tiny overshoot from rounding at full extension is accepted.
  double c2 =
      (wx * wx + wy * wy - g.a1_mm * g.a1_mm - g.a2_mm * g.a2_mm) / (2.0 * g.a1_mm * g.a2_mm);
  constexpr double kReachSlack = 1e-12;
  if (c2 > 1.0 + kReachSlack || c2 < -1.0 - kReachSlack) return std::nullopt;
  c2 = std::clamp(c2, -1.0, 1.0);
  JointSet q;
  q.theta2_rad = std::acos(c2) * (elbow == Elbow::kPositiveTheta2 ? 1.0 : -1.0);
  q.theta1_rad = std::atan2(wy, wx) - std::atan2(g.a2_mm * std::sin(q.theta2_rad),
                                                 g.a1_mm + g.a2_mm * std::cos(q.theta2_rad));
  q.theta1_rad = wrap_angle_rad(q.theta1_rad);
  q.d3_mm = g.P_mm.z() + g.d1_mm - g.d4_mm - p_mm.z();
  q.theta4_rad = wrap_angle_rad(tool_yaw_rad - q.theta1_rad - q.theta2_rad);
  if (!limits.contains(q)) return std::nullopt;
  return q;
}

}  // namespace sm7::controller
