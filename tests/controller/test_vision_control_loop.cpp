// The vision control loop end to end with synthetic robots and cameras (no rendering).
#include <gtest/gtest.h>

#include <cstdio>

#include "controller/trajectory.hpp"
#include "controller/vision_control_loop.hpp"
#include "support_synthetic_rig.hpp"

namespace sm7::controller {
namespace {

using testing::kTargetMm;

const Eigen::Vector3d kStartMm(350.0, 100.0, 250.0);
// The last step stops 3.5 mm before the target (the placement error grows with this distance).
const Eigen::Vector3d kApproachOffsetMm(-15.0, 20.0, 25.0);  // 35.4 mm
const Eigen::Vector3d kApproachMm = kTargetMm + 0.1 * kApproachOffsetMm;

std::vector<JointSet> paper_trajectory(const Eigen::Vector3d& approach_mm = kApproachMm) {
  const Trajectory t = make_trajectory(testing::ik_or_die(kStartMm, 0.4), approach_mm);
  EXPECT_TRUE(t.ok()) << t.message;
  return t.steps;
}

std::vector<vision::CameraParams> exact_cameras() {
  std::vector<vision::CameraParams> c;
  for (const auto& cam : testing::default_pinhole_cameras()) {
    c.push_back(testing::orthographic_from_pinhole(cam, testing::kWorkspaceCentreMm));
  }
  return c;
}

void print_summary(const char* what, const LoopResult& r) {
  std::printf("[%s] status %s", what, to_string(r.status));
  if (r.final_mm) {
    std::printf(", reached (%.3f, %.3f, %.3f) mm, placement error (9) %.4f mm, |e| %.4f mm",
                r.final_mm->x(), r.final_mm->y(), r.final_mm->z(),
                placement_error_rms_mm(*r.final_mm, kTargetMm),
                placement_error_euclidean_mm(*r.final_mm, kTargetMm));
  }
  std::printf("\n");
  for (const CameraResult& c : r.cameras) {
    std::printf("  %s: fit %s, rms (8) %.4f px, %d samples, %zu missing\n", c.name.c_str(),
                vision::to_string(c.fit.status), c.fit.rms_px, c.samples_used,
                c.missing_steps.size());
  }
}

TEST(VisionControlLoop, ExactOrthographicCamerasPlaceOnTheTarget) {
  testing::SyntheticRobot robot;
  testing::SyntheticRig rig(robot, exact_cameras());
  VisionControlLoop loop(robot, rig);
  const auto traj = paper_trajectory();
  const LoopResult r = loop.run(traj);
  print_summary("exact orthographic", r);
  ASSERT_EQ(r.status, LoopStatus::kPlaced) << r.message;
  ASSERT_TRUE(r.final_mm.has_value());
  // The model is exact, so the fit is exact (to ~1e-9 px) and so is the placement: 1e-6 mm.
  EXPECT_LT(placement_error_euclidean_mm(*r.final_mm, kTargetMm), 1e-6);
  EXPECT_LT(placement_error_rms_mm(*r.final_mm, kTargetMm), 1e-6);
  EXPECT_EQ(robot.moves(), static_cast<int>(traj.size()) + 1);
  EXPECT_EQ(r.final_command->theta4_rad, traj.back().theta4_rad);  // θ4 held
  ASSERT_EQ(r.steps.size(), traj.size());
  for (const CameraResult& c : r.cameras) {
    EXPECT_TRUE(c.valid());
    EXPECT_EQ(c.samples_used, 21);
    EXPECT_TRUE(c.missing_steps.empty());
    EXPECT_LT(c.fit.rms_px, 1e-6);
  }
  // Steps 0, 1: fewer than 3 samples, no model, no estimate. Step 2: 3 samples fit exactly but
  // do not determine C (6 equations, the two-fold mirror ambiguity): every fit says ambiguous, no
  // model, no estimate. From 4 non-coplanar samples on the exact model is recovered and the
  // estimate is the target.
  EXPECT_FALSE(r.steps[0].target_estimate.has_value());
  EXPECT_FALSE(r.steps[1].target_estimate.has_value());
  EXPECT_FALSE(r.steps[2].target_estimate.has_value());
  for (const CameraStep& c : r.steps[2].cameras)
    EXPECT_EQ(c.fit_status, vision::FitStatus::kAmbiguous);
  for (size_t i = 3; i < r.steps.size(); ++i) {
    ASSERT_TRUE(r.steps[i].target_estimate.has_value()) << "step " << i;
    EXPECT_TRUE(r.steps[i].target_estimate->ok()) << "step " << i;
    ASSERT_TRUE(r.steps[i].target_estimate_mm.has_value());
    EXPECT_LT((*r.steps[i].target_estimate_mm - kTargetMm).norm(), 1e-6) << "step " << i;
  }
  // The per-step records: F is (1) of the encoders.
  for (const StepRecord& s : r.steps) {
    EXPECT_LT((s.F_mm - forward_kinematics(s.encoders)).norm(), 1e-12);
  }
}

TEST(VisionControlLoop, PerspectiveCamerasConverge) {
  testing::SyntheticRobot robot;
  testing::SyntheticRig rig(robot, testing::default_pinhole_cameras());
  VisionControlLoop loop(robot, rig);
  const LoopResult r = loop.run(paper_trajectory());
  print_summary("perspective", r);
  ASSERT_EQ(r.status, LoopStatus::kPlaced) << r.message;
  for (const CameraResult& c : r.cameras) EXPECT_TRUE(c.missing_steps.empty()) << c.name;
  const double e9 = placement_error_rms_mm(*r.final_mm, kTargetMm);
  // The orthographic model of a perspective camera leaves a model error that grows with the
  // extrapolation from the last samples to the target (measured 2026-12-21: 1.0775 mm at 3.5 mm,
  // noise-free); the paper reaches 0.505 mm on real cameras. Held to 1.2 mm (+11 %).
  EXPECT_LT(e9, 1.2);
  // Convergence along the trajectory: print the estimate's distance to the target per step.
  std::printf("  target estimate error along the trajectory (mm):");
  for (const StepRecord& s : r.steps) {
    if (s.target_estimate_mm) std::printf(" %.3f", (*s.target_estimate_mm - kTargetMm).norm());
  }
  std::printf("\n");
}

TEST(VisionControlLoop, PerspectivePlacementErrorGrowsWithTheApproachDistance) {
  // Where the trajectory stops before the target: 0, 3.5, 7.1 and 35.4 mm. The last leaves a
  // residual (~12 px) above the default bound (kDefaultMaxResidualPx): refused by default, so the
  // sweep accepts residuals up to kUnreachableResidualPx to see the error grow.
  {
    testing::SyntheticRobot robot;
    testing::SyntheticRig rig(robot, testing::default_pinhole_cameras());
    VisionControlLoop loop(robot, rig);
    const LoopResult r = loop.run(paper_trajectory(kTargetMm + kApproachOffsetMm));
    EXPECT_EQ(r.status, LoopStatus::kEstimatorFailed);
    ASSERT_TRUE(r.final_estimate.has_value());
    EXPECT_EQ(r.final_estimate->status, JointEstimateStatus::kResidualAboveBound);
  }
  LoopOptions loose;
  loose.estimator.max_residual_px = kUnreachableResidualPx;
  double previous = 0.0;
  for (double k : {0.0, 0.1, 0.2, 1.0}) {
    testing::SyntheticRobot robot;
    testing::SyntheticRig rig(robot, testing::default_pinhole_cameras());
    VisionControlLoop loop(robot, rig, loose);
    const LoopResult r = loop.run(paper_trajectory(kTargetMm + k * kApproachOffsetMm));
    ASSERT_EQ(r.status, LoopStatus::kPlaced) << r.message;
    const double e9 = placement_error_rms_mm(*r.final_mm, kTargetMm);
    std::printf(
        "[perspective] last step %.1f mm before the target: placement error (9) %.3f mm, "
        "target residual %.2f px rms\n",
        (k * kApproachOffsetMm).norm(), e9, r.final_estimate->residual_rms_px);
    EXPECT_GE(e9, previous);  // no samples near the target, nothing to compensate (region B)
    previous = e9;
  }
}

TEST(VisionControlLoop, PerspectiveCamerasWithNoiseAndQuantisedEncoders) {
  // 0.2 px pixel noise (a detector's corner noise), 0.001° / 0.01 mm encoder steps.
  testing::SyntheticRobot robot(1e-3 * 3.14159265358979 / 180.0, 0.01);
  testing::SyntheticRig rig(robot, testing::default_pinhole_cameras());
  rig.set_noise(0.2, 42);
  VisionControlLoop loop(robot, rig);
  const LoopResult r = loop.run(paper_trajectory());
  print_summary("perspective + noise", r);
  ASSERT_EQ(r.status, LoopStatus::kPlaced) << r.message;
  // Measured 0.9793 mm (core/random.hpp's draws from seed 42, 2026-12-21); held to 1.1 mm (+12 %).
  EXPECT_LT(placement_error_rms_mm(*r.final_mm, kTargetMm), 1.1);
}

TEST(VisionControlLoop, OccludedStepsAreReported) {
  testing::SyntheticRobot robot;
  testing::SyntheticRig rig(robot, testing::default_pinhole_cameras());
  // Region A type 3 for camera 0 (steps 9–11), region B type 2 for camera 2 (steps 19, 20).
  for (int s : {9, 10, 11}) rig.occlude(0, s);
  for (int s : {19, 20}) rig.occlude(2, s);
  VisionControlLoop loop(robot, rig);
  const LoopResult r = loop.run(paper_trajectory());
  print_summary("perspective, occluded", r);
  ASSERT_EQ(r.status, LoopStatus::kPlaced) << r.message;
  EXPECT_EQ(r.cameras[0].missing_steps, (std::vector<int>{9, 10, 11}));
  EXPECT_TRUE(r.cameras[1].missing_steps.empty());
  EXPECT_EQ(r.cameras[2].missing_steps, (std::vector<int>{19, 20}));
  EXPECT_EQ(r.cameras[0].samples_used, 18);
  EXPECT_EQ(r.cameras[2].samples_used, 19);
  EXPECT_EQ(r.cameras[2].fit.samples_used, 19);
  EXPECT_FALSE(r.steps[10].cameras[0].pixel.has_value());
  EXPECT_TRUE(r.steps[10].cameras[1].pixel.has_value());
  // Measured 1.0495 mm, noise-free (2026-12-21); held to 1.2 mm (+14 %).
  EXPECT_LT(placement_error_rms_mm(*r.final_mm, kTargetMm), 1.2);
}

TEST(VisionControlLoop, TooFewCamerasSendsNoFinalCommand) {
  testing::SyntheticRobot robot;
  testing::SyntheticRig rig(robot, exact_cameras());
  auto target = rig.look(Look::target());
  target[0].reset();  // two cameras do not see the target
  target[1].reset();
  VisionControlLoop loop(robot, rig);
  const auto traj = paper_trajectory();
  const LoopResult r = loop.run(traj, target);
  EXPECT_EQ(r.status, LoopStatus::kTooFewCameras) << r.message;
  EXPECT_FALSE(r.final_command.has_value());
  EXPECT_EQ(robot.moves(), static_cast<int>(traj.size()));  // no final command
}

TEST(VisionControlLoop, EstimatorFailureSendsNoFinalCommand) {
  // The target pixels are those of a point out of reach.
  testing::SyntheticRobot robot;
  testing::SyntheticRig rig(robot, exact_cameras(), Eigen::Vector3d(780.0, -250.0, 150.0));
  VisionControlLoop loop(robot, rig);
  const auto traj = paper_trajectory();
  const LoopResult r = loop.run(traj);
  EXPECT_EQ(r.status, LoopStatus::kEstimatorFailed) << r.message;
  ASSERT_TRUE(r.final_estimate.has_value());
  EXPECT_EQ(r.final_estimate->status, JointEstimateStatus::kUnreachable);
  EXPECT_FALSE(r.final_command.has_value());
  EXPECT_EQ(robot.moves(), static_cast<int>(traj.size()));
}

TEST(VisionControlLoop, TrajectoryOutsideTheLimitsMovesNothing) {
  testing::SyntheticRobot robot;
  testing::SyntheticRig rig(robot, exact_cameras());
  VisionControlLoop loop(robot, rig);
  auto traj = paper_trajectory();
  traj[5].d3_mm = -1.0;
  const LoopResult r = loop.run(traj);
  EXPECT_EQ(r.status, LoopStatus::kTrajectoryOutsideLimits);
  EXPECT_EQ(robot.moves(), 0);
  EXPECT_EQ(loop.run({}).status, LoopStatus::kEmptyTrajectory);
}

TEST(VisionControlLoop, PlacementErrorIsEquationNine) {
  // (9): sqrt((1 + 4 + 4) / 3) = sqrt(3).
  const Eigen::Vector3d a(1.0, 2.0, 3.0), b(0.0, 0.0, 1.0);
  EXPECT_DOUBLE_EQ(placement_error_rms_mm(a, b), std::sqrt(3.0));
  EXPECT_DOUBLE_EQ(placement_error_euclidean_mm(a, b), 3.0);
  // The paper's no-obstacle run: reached (513.356, −242.912, 132.337) gives 0.505 mm.
  EXPECT_NEAR(placement_error_rms_mm({513.356, -242.912, 132.337}, kTargetMm), 0.505, 5e-4);
}

}  // namespace
}  // namespace sm7::controller
