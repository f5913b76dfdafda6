// Equations (6), (7): the joint estimator against known joints with exact orthographic cameras, and
// its statuses.
#include <gtest/gtest.h>

#include <cmath>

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

TEST(JointEstimator, StatusNames) {
  EXPECT_STREQ(to_string(JointEstimateStatus::kConverged), "converged");
  EXPECT_STREQ(to_string(JointEstimateStatus::kUnreachable), "unreachable");
  EXPECT_STREQ(to_string(JointEstimateStatus::kOutsideLimits), "outside_limits");
  EXPECT_STREQ(to_string(JointEstimateStatus::kTooFewCameras), "too_few_cameras");
}

}  // namespace
}  // namespace sm7::controller
