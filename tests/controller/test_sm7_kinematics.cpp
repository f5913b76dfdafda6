// Equation (1), its Jacobian, the inverse kinematics and the limits, each against an independent
// computation.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

#include "controller/sm7_kinematics.hpp"
#include "core/random.hpp"

namespace sm7::controller {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// The SM7 as a chain of homogeneous transforms, link by link.
Eigen::Vector3d chained_transforms(const JointSet& q, const SM7Geometry& g) {
  using Eigen::AngleAxisd;
  using Eigen::Translation3d;
  using Eigen::Vector3d;
  const Eigen::Isometry3d T01 =
      Translation3d(0, 0, g.d1_mm) * AngleAxisd(q.theta1_rad, Vector3d::UnitZ());
  const Eigen::Isometry3d T12 =
      Translation3d(g.a1_mm, 0, 0) * AngleAxisd(q.theta2_rad, Vector3d::UnitZ());
  const Eigen::Isometry3d T23(Translation3d(g.a2_mm, 0, -q.d3_mm));
  const Eigen::Isometry3d T34 =
      Translation3d(0, 0, -g.d4_mm) * AngleAxisd(q.theta4_rad, Vector3d::UnitZ());
  return T01 * T12 * T23 * T34 * g.P_mm;
}

JointSet random_in_limits(CounterRng& rng, const JointLimits& l) {
  auto u = [&rng](double a, double b) { return a + (b - a) * rng.uniform(); };
  return {u(l.theta1_min_rad, l.theta1_max_rad), u(l.theta2_min_rad, l.theta2_max_rad),
          u(l.d3_min_mm, l.d3_max_mm), u(l.theta4_min_rad, l.theta4_max_rad)};
}

TEST(SM7Kinematics, LimitsAreTheModelled) {
  const JointLimits l = sm7_joint_limits();
  EXPECT_DOUBLE_EQ(l.theta1_min_rad, -110 * kDeg);
  EXPECT_DOUBLE_EQ(l.theta1_max_rad, 110 * kDeg);
  EXPECT_DOUBLE_EQ(l.theta2_min_rad, -145 * kDeg);
  EXPECT_DOUBLE_EQ(l.theta2_max_rad, 145 * kDeg);
  EXPECT_DOUBLE_EQ(l.d3_min_mm, 0.0);
  EXPECT_DOUBLE_EQ(l.d3_max_mm, 200.0);
  EXPECT_DOUBLE_EQ(l.theta4_min_rad, -360 * kDeg);
  EXPECT_DOUBLE_EQ(l.theta4_max_rad, 360 * kDeg);
  EXPECT_TRUE(l.contains({0, 0, 100, 0}));
  EXPECT_FALSE(l.contains({0, 0, 200.001, 0}));
  EXPECT_TRUE(l.contains({0, 0, 200.001, 0}, 0.01));
  EXPECT_FALSE(l.contains({111 * kDeg, 0, 100, 0}));
}

// That models/sm7.xml has these same limits is checked against the compiled MuJoCo model in
// tests/integration/test_kinematics_matches_mujoco.cpp.

TEST(SM7Kinematics, ForwardMatchesChainedTransforms) {
  // A second geometry with a tool offset off the axis exercises the Px, Py terms of (1).
  SM7Geometry off_axis;
  off_axis.P_mm = {12.0, -7.0, -46.6};
  CounterRng rng(1);
  for (const SM7Geometry& g : {SM7Geometry{}, off_axis}) {
    for (int i = 0; i < 200; ++i) {
      const JointSet q = random_in_limits(rng, sm7_joint_limits());
      // Both are ~10 flops of doubles on mm-sized numbers: agreement to 1e-9 mm.
      EXPECT_LT((forward_kinematics(q, g) - chained_transforms(q, g)).norm(), 1e-9);
    }
  }
}

TEST(SM7Kinematics, HomePoseByHand) {
  // θ = 0: the arm along +x, P at a1 + a2 and 387 − 67.05 − 46.6 mm.
  const Eigen::Vector3d F = forward_kinematics({0, 0, 0, 0});
  EXPECT_NEAR(F.x(), 650.0, 1e-12);
  EXPECT_NEAR(F.y(), 0.0, 1e-12);
  EXPECT_NEAR(F.z(), 273.35, 1e-12);
}

TEST(SM7Kinematics, JacobianMatchesCentralDifferences) {
  SM7Geometry off_axis;
  off_axis.P_mm = {12.0, -7.0, -46.6};
  CounterRng rng(2);
  for (const SM7Geometry& g : {SM7Geometry{}, off_axis}) {
    for (int i = 0; i < 100; ++i) {
      const JointSet q = random_in_limits(rng, sm7_joint_limits());
      const auto J = kinematic_jacobian(q, g);
      const double h = 1e-6;
      for (int c = 0; c < 4; ++c) {
        JointSet qp = q, qm = q;
        double* vp[4] = {&qp.theta1_rad, &qp.theta2_rad, &qp.d3_mm, &qp.theta4_rad};
        double* vm[4] = {&qm.theta1_rad, &qm.theta2_rad, &qm.d3_mm, &qm.theta4_rad};
        *vp[c] += h;
        *vm[c] -= h;
        const Eigen::Vector3d fd =
            (forward_kinematics(qp, g) - forward_kinematics(qm, g)) / (2 * h);
        // Central differences: truncation ~h²·650 mm ≈ 1e-9, rounding ~1e-16·650/h ≈ 1e-7.
        EXPECT_LT((J.col(c) - fd).norm(), 1e-6) << "column " << c;
      }
    }
  }
  // P on the θ4 axis: the θ4 column is zero.
  EXPECT_LT(kinematic_jacobian({0.3, -1.0, 50, 2.0}).col(3).norm(), 1e-12);
}

TEST(SM7Kinematics, InverseRoundTrip) {
  CounterRng rng(3);
  const JointLimits l = sm7_joint_limits();
  int solved = 0;
  for (int i = 0; i < 500; ++i) {
    JointSet q = random_in_limits(rng, l);
    if (std::abs(q.theta2_rad) < 1e-3) continue;  // near full extension θ2 is ill-conditioned
    const Eigen::Vector3d p = forward_kinematics(q);
    const double yaw = tool_yaw_of(q);
    const auto sol = inverse_kinematics(p, yaw, elbow_of(q));
    ASSERT_TRUE(sol.has_value());
    ++solved;
    // Same point (1e-9 mm), same elbow, same θ1..d3 (1e-9), same yaw modulo a turn.
    EXPECT_LT((forward_kinematics(*sol) - p).norm(), 1e-9);
    EXPECT_NEAR(sol->theta1_rad, q.theta1_rad, 1e-9);
    EXPECT_NEAR(sol->theta2_rad, q.theta2_rad, 1e-9);
    EXPECT_NEAR(sol->d3_mm, q.d3_mm, 1e-9);
    EXPECT_NEAR(wrap_angle_rad(tool_yaw_of(*sol) - yaw), 0.0, 1e-9);
    EXPECT_TRUE(l.contains(*sol));
  }
  EXPECT_GT(solved, 450);
}

TEST(SM7Kinematics, InverseOfThePaperTarget) {
  const Eigen::Vector3d target(512.949, -243.686, 132.300);
  for (Elbow e : {Elbow::kPositiveTheta2, Elbow::kNegativeTheta2}) {
    const auto q = inverse_kinematics(target, 0.0, e);
    ASSERT_TRUE(q.has_value());
    EXPECT_EQ(elbow_of(*q), e);
    EXPECT_NEAR(q->d3_mm, 273.35 - 132.3, 1e-9);
    EXPECT_LT((forward_kinematics(*q) - target).norm(), 1e-9);
  }
}

TEST(SM7Kinematics, InverseReportsUnreachable) {
  // Beyond a1 + a2 = 650 mm, inside |a1 − a2| = 150 mm, z outside the d3 stroke, θ1 beyond 110°.
  EXPECT_FALSE(inverse_kinematics({700, 0, 200}, 0, Elbow::kPositiveTheta2));
  EXPECT_FALSE(inverse_kinematics({100, 0, 200}, 0, Elbow::kPositiveTheta2));
  EXPECT_FALSE(inverse_kinematics({500, 0, 300}, 0, Elbow::kPositiveTheta2));     // d3 < 0
  EXPECT_FALSE(inverse_kinematics({500, 0, 50}, 0, Elbow::kPositiveTheta2));      // d3 > 200
  EXPECT_FALSE(inverse_kinematics({-600, -50, 200}, 0, Elbow::kPositiveTheta2));  // θ1 ≈ −175°
  EXPECT_FALSE(inverse_kinematics({NAN, 0, 200}, 0, Elbow::kPositiveTheta2));
}

TEST(SM7Kinematics, WrapAngle) {
  EXPECT_NEAR(wrap_angle_rad(3 * std::numbers::pi), std::numbers::pi, 1e-12);
  EXPECT_NEAR(wrap_angle_rad(-std::numbers::pi), std::numbers::pi, 1e-12);
  EXPECT_NEAR(wrap_angle_rad(0.5 - 4 * std::numbers::pi), 0.5, 1e-12);
}

}  // namespace
}  // namespace sm7::controller
