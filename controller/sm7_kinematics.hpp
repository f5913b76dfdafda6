#pragma once
// Forward kinematics of the Samsung SM7 SCARA, the corrected equation (1) (docs/paper.md):
//
//   Fx = a1 cos θ1 + a2 cos(θ1+θ2) + cos(θ1+θ2+θ4) Px − sin(θ1+θ2+θ4) Py
//   Fy = a1 sin θ1 + a2 sin(θ1+θ2) + sin(θ1+θ2+θ4) Px + cos(θ1+θ2+θ4) Py
//   Fz = Pz + d1 − d3 − d4
//
// in the robot's base frame, which is MuJoCo's world frame. Lengths in mm, angles in radians.
#include <Eigen/Core>
#include <optional>

namespace sm7::controller {

struct SM7Geometry {
  double a1_mm = 400.0;
  double a2_mm = 250.0;
  double d1_mm = 387.0;
  double d4_mm = 67.05;
  Eigen::Vector3d P_mm{0.0, 0.0, -46.6};  // equation (2): the tool point in the last joint's frame
};

// One joint set. θ3 of the paper is the prismatic stroke d3 (positive down).
struct JointSet {
  double theta1_rad = 0.0;
  double theta2_rad = 0.0;
  double d3_mm = 0.0;
  double theta4_rad = 0.0;
};

struct JointLimits {
  double theta1_min_rad, theta1_max_rad;
  double theta2_min_rad, theta2_max_rad;
  double d3_min_mm, d3_max_mm;
  double theta4_min_rad, theta4_max_rad;
  bool contains(const JointSet& q, double slack = 0.0) const;
};

// The SM7's limits as modelled in models/sm7.xml (the model and this must agree; a test checks it).
JointLimits sm7_joint_limits();

// Equation (1): the tool point P in the base frame, mm.
Eigen::Vector3d forward_kinematics(const JointSet& q, const SM7Geometry& g = {});

// dF/d(θ1, θ2, d3, θ4), 3x4, mm per rad (mm per mm for d3).
Eigen::Matrix<double, 3, 4> kinematic_jacobian(const JointSet& q, const SM7Geometry& g = {});

// Which of the two planar-arm solutions inverse_kinematics returns: the sign of θ2.
enum class Elbow { kPositiveTheta2, kNegativeTheta2 };

// The elbow of a joint set (θ2 == 0 counts as positive).
Elbow elbow_of(const JointSet& q);

// The tool yaw θ1 + θ2 + θ4: the direction of the last joint's x axis in the base frame.
double tool_yaw_of(const JointSet& q);

// Wraps an angle into (−π, π].
double wrap_angle_rad(double a);

// Analytic inverse of equation (1): the joint set that puts P at p_mm with tool yaw θ1+θ2+θ4 =
// tool_yaw_rad (θ4 wrapped into (−π, π], inside the θ4 limits). nullopt when p_mm is out of the
// arm's reach, not finite, or the solution with this elbow lies outside `limits`.
std::optional<JointSet> inverse_kinematics(const Eigen::Vector3d& p_mm, double tool_yaw_rad,
                                           Elbow elbow, const SM7Geometry& g = {},
                                           const JointLimits& limits = sm7_joint_limits());

}  // namespace sm7::controller
