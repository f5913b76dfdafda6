// Equations (6), (7): the joint estimator against known joints with exact orthographic cameras, and
// its statuses.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>

#include "controller/joint_estimator.hpp"
#include "support_synthetic_rig.hpp"

namespace sm7::controller {
namespace {

using testing::kTargetMm;
using testing::orthographic_project;

// Three exact orthographic cameras, the weak-perspective models of the default pinhole cameras.
std::vector<std::optional<vision::CameraParams>> exact_models() {
  std::vector<std::optional<vision::CameraParams>> m;
  for (const auto& cam : testing::default_pinhole_cameras()) {
    m.push_back(testing::orthographic_from_pinhole(cam, testing::kWorkspaceCentreMm));
  }
  return m;
}

std::vector<Observation> pixels_of(const std::vector<std::optional<vision::CameraParams>>& models,
                                   const Eigen::Vector3d& p_mm) {
  std::vector<Observation> px;
  for (const auto& C : models) px.push_back(orthographic_project(*C, p_mm));
  return px;
}

const JointSet kTargetJoints = testing::ik_or_die(kTargetMm);

JointSet perturbed(JointSet q) {
  q.theta1_rad += 0.3;
  q.theta2_rad -= 0.4;
  q.d3_mm += 40.0;
  return q;
}

TEST(JointEstimator, RecoversTheTargetJointsWithExactCameras) {
  const auto models = exact_models();
  JointSet initial = perturbed(kTargetJoints);
  initial.theta4_rad = 1.25;
  const JointEstimate e = estimate_joints(models, pixels_of(models, kTargetMm), initial);
  ASSERT_EQ(e.status, JointEstimateStatus::kConverged) << to_string(e.status);
  // Exact cameras and an exact target: the minimum is the IK solution, to rounding (1e-9).
  EXPECT_NEAR(e.joints.theta1_rad, kTargetJoints.theta1_rad, 1e-9);
  EXPECT_NEAR(e.joints.theta2_rad, kTargetJoints.theta2_rad, 1e-9);
  EXPECT_NEAR(e.joints.d3_mm, kTargetJoints.d3_mm, 1e-9);
  EXPECT_EQ(e.joints.theta4_rad, 1.25);  // held: θ4 cannot move P
  EXPECT_EQ(e.cameras_used, 3);
  ASSERT_EQ(e.residual_px.size(), 3u);
  for (const auto& r : e.residual_px) {
    ASSERT_TRUE(r.has_value());
    EXPECT_LT(*r, 1e-6);
  }
  EXPECT_LT((forward_kinematics(e.joints) - kTargetMm).norm(), 1e-8);
  EXPECT_LT(e.iterations, 20);
}

TEST(JointEstimator, TwoCamerasSufficeAndTheThirdIsReportedUnused) {
  const auto models = exact_models();
  auto px = pixels_of(models, kTargetMm);
  px[1].reset();
  const JointEstimate e = estimate_joints(models, px, perturbed(kTargetJoints));
  ASSERT_TRUE(e.ok()) << to_string(e.status);
  EXPECT_EQ(e.cameras_used, 2);
  EXPECT_FALSE(e.residual_px[1].has_value());
  EXPECT_LT((forward_kinematics(e.joints) - kTargetMm).norm(), 1e-8);
}

TEST(JointEstimator, FewerThanTwoCameras) {
  auto models = exact_models();
  auto px = pixels_of(models, kTargetMm);
  models[0].reset();  // no model
  px[1].reset();      // no target observation
  const JointEstimate e = estimate_joints(models, px, kTargetJoints);
  EXPECT_EQ(e.status, JointEstimateStatus::kTooFewCameras);
  EXPECT_EQ(e.cameras_used, 1);
  EXPECT_FALSE(e.ok());
}

TEST(JointEstimator, NonFiniteInput) {
  const auto models = exact_models();
  auto px = pixels_of(models, kTargetMm);
  px[2] = Eigen::Vector2d(NAN, 100.0);
  EXPECT_EQ(estimate_joints(models, px, kTargetJoints).status,
            JointEstimateStatus::kNonFiniteInput);

  auto bad_models = models;
  (*bad_models[0])(4) = INFINITY;
  EXPECT_EQ(estimate_joints(bad_models, pixels_of(models, kTargetMm), kTargetJoints).status,
            JointEstimateStatus::kNonFiniteInput);

  JointSet initial = kTargetJoints;
  initial.d3_mm = NAN;
  EXPECT_EQ(estimate_joints(models, pixels_of(models, kTargetMm), initial).status,
            JointEstimateStatus::kNonFiniteInput);
}

TEST(JointEstimator, UnreachableTargetIsReportedNotCommanded) {
  // 819 mm from the base axis, 169 mm beyond a1 + a2 = 650 mm; z inside the stroke.
  const auto models = exact_models();
  const Eigen::Vector3d far(780.0, -250.0, 150.0);
  const JointEstimate e = estimate_joints(models, pixels_of(models, far), kTargetJoints);
  EXPECT_EQ(e.status, JointEstimateStatus::kUnreachable) << to_string(e.status);
  EXPECT_FALSE(e.ok());
  // Never a NaN, even in failure; the iterate stays inside the limits.
  EXPECT_TRUE(std::isfinite(e.residual_rms_px));
  EXPECT_TRUE(sm7_joint_limits().contains(e.joints));
  EXPECT_GT(e.residual_rms_px, JointEstimatorOptions{}.max_residual_px);
}

TEST(JointEstimator, TargetBeyondTheStrokeIsOutsideLimits) {
  // z = 350 mm needs d3 = 273.35 − 350 < 0: 77 mm above the stroke.
  const auto models = exact_models();
  const Eigen::Vector3d high(500.0, -200.0, 350.0);
  const JointEstimate e = estimate_joints(models, pixels_of(models, high), kTargetJoints);
  EXPECT_EQ(e.status, JointEstimateStatus::kOutsideLimits) << to_string(e.status);
  EXPECT_DOUBLE_EQ(e.joints.d3_mm, 0.0);  // projected onto the bound
}

TEST(JointEstimator, TargetJustInsideTheStrokeConverges) {
  // d3 = 199.9 mm: 0.1 mm inside the limit.
  const auto models = exact_models();
  const Eigen::Vector3d low(500.0, -200.0, 273.35 - 199.9);
  const JointEstimate e = estimate_joints(models, pixels_of(models, low), kTargetJoints);
  ASSERT_TRUE(e.ok()) << to_string(e.status);
  EXPECT_NEAR(e.joints.d3_mm, 199.9, 1e-9);
}

TEST(JointEstimator, StraightArmAtTheInitialGuessIsSingular) {
  // θ2 = 0: the θ1 and θ2 columns of B are parallel.
  const auto models = exact_models();
  const JointEstimate e =
      estimate_joints(models, pixels_of(models, kTargetMm), JointSet{-0.3, 0.0, 100.0, 0.0});
  EXPECT_EQ(e.status, JointEstimateStatus::kSingularJacobian) << to_string(e.status);
}

TEST(JointEstimator, MismatchedSizesThrow) {
  const auto models = exact_models();
  auto px = pixels_of(models, kTargetMm);
  px.pop_back();
  EXPECT_THROW(estimate_joints(models, px, kTargetJoints), std::invalid_argument);
}

// Camera 0's target pixel 30 px off (the models and the target disagree): the minimiser leaves a
// residual of several px, above the default bound (5 px) and below kUnreachableResidualPx: its own
// status, residual_above_bound, not converged. A bound set above it accepts the same solution.
TEST(JointEstimator, AResidualAboveTheBoundIsItsOwnStatus) {
  const auto models = exact_models();
  auto px = pixels_of(models, kTargetMm);
  (*px[0])(0) += 30.0;
  const JointEstimate e = estimate_joints(models, px, perturbed(kTargetJoints));
  EXPECT_EQ(e.status, JointEstimateStatus::kResidualAboveBound) << to_string(e.status);
  EXPECT_FALSE(e.ok());
  double worst = 0.0;
  for (size_t q = 0; q < models.size(); ++q) {
    // the residual as reported, recomputed from the joints returned
    const double r = (orthographic_project(*models[q], forward_kinematics(e.joints)) - *px[q]).norm();
    EXPECT_NEAR(*e.residual_px[q], r, 1e-9);
    worst = std::max(worst, r);
  }
  EXPECT_GT(worst, kDefaultMaxResidualPx);
  EXPECT_LT(worst, kUnreachableResidualPx);

  JointEstimatorOptions loose;
  loose.max_residual_px = worst + 1.0;
  const JointEstimate accepted = estimate_joints(models, px, perturbed(kTargetJoints), loose);
  EXPECT_EQ(accepted.status, JointEstimateStatus::kConverged) << to_string(accepted.status);
  EXPECT_EQ(accepted.joints.theta1_rad, e.joints.theta1_rad);
  EXPECT_EQ(accepted.joints.d3_mm, e.joints.d3_mm);
}

// Cost (6) at joints q.
double cost_at(const std::vector<std::optional<vision::CameraParams>>& models,
               const std::vector<Observation>& px, const JointSet& q) {
  double J = 0.0;
  for (size_t c = 0; c < models.size(); ++c)
    J += (orthographic_project(*models[c], forward_kinematics(q)) - *px[c]).squaredNorm();
  return J;
}

// A target a few mm below the stroke (d3 would be 203 mm): d3 rests on its bound, and the step
// (7), solved for all three variables and then projected, moves θ1, θ2 to compensate a d3 motion
// that cannot happen, so the iteration stops where θ1, θ2 could still go downhill. That stop is a
// stall, not a convergence; checked independently by lowering the cost (6) along θ1, θ2 with d3
// held, by central differences.
TEST(JointEstimator, AStopShortOfTheBoundedMinimiserIsAStall) {
  const auto models = exact_models();
  const Eigen::Vector3d low(kTargetMm.x(), kTargetMm.y(), 273.35 - 203.0);
  const auto px = pixels_of(models, low);
  const JointEstimate e = estimate_joints(models, px, kTargetJoints);
  ASSERT_EQ(e.joints.d3_mm, sm7_joint_limits().d3_max_mm);
  // gradient descent on θ1, θ2 alone (d3 at its bound), from the joints returned
  JointSet q = e.joints;
  const double J0 = cost_at(models, px, q);
  for (int it = 0; it < 2000; ++it) {
    const double h = 1e-7;
    JointSet a = q, b = q, c = q, d = q;
    a.theta1_rad += h, b.theta1_rad -= h, c.theta2_rad += h, d.theta2_rad -= h;
    const double g1 = (cost_at(models, px, a) - cost_at(models, px, b)) / (2 * h);
    const double g2 = (cost_at(models, px, c) - cost_at(models, px, d)) / (2 * h);
    q.theta1_rad -= 1e-8 * g1;
    q.theta2_rad -= 1e-8 * g2;
  }
  const double J1 = cost_at(models, px, q);
  std::cout << "stop at cost " << J0 << " px^2; with d3 held, theta1/theta2 reach " << J1 << "\n";
  ASSERT_LT(J1, 0.9 * J0) << "the stop is not short of the bounded minimiser";
  EXPECT_EQ(e.status, JointEstimateStatus::kStalled) << to_string(e.status);
  EXPECT_FALSE(e.ok());
}

TEST(JointEstimator, StatusNames) {
  EXPECT_STREQ(to_string(JointEstimateStatus::kConverged), "converged");
  EXPECT_STREQ(to_string(JointEstimateStatus::kUnreachable), "unreachable");
  EXPECT_STREQ(to_string(JointEstimateStatus::kOutsideLimits), "outside_limits");
  EXPECT_STREQ(to_string(JointEstimateStatus::kTooFewCameras), "too_few_cameras");
  EXPECT_STREQ(to_string(JointEstimateStatus::kStalled), "stalled");
  EXPECT_STREQ(to_string(JointEstimateStatus::kResidualAboveBound), "residual_above_bound");
}

}  // namespace
}  // namespace sm7::controller
