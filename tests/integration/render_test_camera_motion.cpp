// A camera that moves during a run: with a bump at the middle step of the paper's scene, the ground
// truth after the bump follows the moved camera (the detector on the rendered image agrees with it,
// the projection through the unmoved camera does not), before it the camera's own pose; a jitter
// is the trial seed's, the same in every run.
#include <gtest/gtest.h>

#include <cmath>

#include "app/rig/camera_poses.hpp"
#include "app/rig/trial.hpp"
#include "app/scenario/scenario.hpp"
#include "core/units.hpp"
#include "sim/camera_motion.hpp"
#include "support_cli.hpp"

namespace sm7::app {
namespace {

// The pinhole of a scenario camera at a pose, written out (fovy vertical, square pixels, principal
// point at the image centre: core/gray_image.hpp's convention), independent of sim/camera_geometry.
Eigen::Vector2d pinhole(const sim::CameraSpec& c, const Eigen::Matrix3d& R_CW,
                        const Eigen::Vector3d& p_WC_mm, const Eigen::Vector3d& p_mm) {
  const double f = 0.5 * c.height_px / std::tan(0.5 * c.fovy_deg / kDegPerRad);
  const Eigen::Vector3d q = R_CW * (p_mm - p_WC_mm);
  return {0.5 * (c.width_px - 1) + f * q.x() / q.z(), 0.5 * (c.height_px - 1) + f * q.y() / q.z()};
}

// Tolerances. The tag centre is P; F_mm is (1) of the encoders, within ~0.01 mm of P (encoder
// counts), i.e. well under 0.05 px at 2 m: so a projection of F_mm matches the truth to 0.1 px. The
// detector's centre is within 1 px of the truth in the scenario's noisy images (its clean rms is
// 0.15 px: render_test_detector_accuracy). A 10 mm / 1° bump moves the tag by ~25 px.
constexpr double kProjectionTolPx = 0.1;
constexpr double kDetectorTolPx = 1.0;
constexpr double kMovedAtLeastPx = 10.0;

TEST(CameraMotion, BumpAtTheMiddleStepMovesTheGroundTruth) {
  Scenario s = load_scenario(testing::kPaperScene);
  const int n = static_cast<int>(s.trajectory.size());
  const int K = n / 2, cam = 1;
  s.camera_motions.resize(s.cameras.size());
  s.camera_motions[cam].bump = sim::CameraBump{K, {{10.0, 0.0, 0.0}, {0.0, 1.0, 0.0}}};
  Cell cell(s);
  const TrialResult r = run_trial(cell, 0);
  ASSERT_EQ(static_cast<int>(r.steps.size()), n);

  const sim::CameraSpec& spec = s.cameras[cam];
  const Eigen::Matrix3d R_CW = sim::camera_rotation_CW(spec);
  // The moved camera, written out: centre + R_WC t, rotation R_WC · Ry(1°).
  const double a = 1.0 / kDegPerRad;
  Eigen::Matrix3d Ry;
  Ry << std::cos(a), 0, std::sin(a), 0, 1, 0, -std::sin(a), 0, std::cos(a);
  const Eigen::Matrix3d R_CW_moved = (R_CW.transpose() * Ry).transpose();
  const Eigen::Vector3d p_moved = spec.position_mm + R_CW.transpose() * Eigen::Vector3d(10, 0, 0);

  int compared = 0;
  for (const TrialStep& step : r.steps) {
    const StepCamera& sc = step.cameras[cam];
    ASSERT_TRUE(sc.truth_px) << "step " << step.step;
    const Eigen::Vector2d unmoved = pinhole(spec, R_CW, spec.position_mm, step.F_mm);
    const Eigen::Vector2d moved = pinhole(spec, R_CW_moved, p_moved, step.F_mm);
    if (step.step < K) {
      EXPECT_LE((*sc.truth_px - unmoved).norm(), kProjectionTolPx) << "step " << step.step;
    } else {
      EXPECT_LE((*sc.truth_px - moved).norm(), kProjectionTolPx) << "step " << step.step;
      EXPECT_GE((*sc.truth_px - unmoved).norm(), kMovedAtLeastPx) << "step " << step.step;
    }
    if (sc.detected_px) {
      EXPECT_LE((*sc.detected_px - *sc.truth_px).norm(), kDetectorTolPx) << "step " << step.step;
      compared += step.step >= K;
    }
    // The other cameras stay put.
    for (int c = 0; c < static_cast<int>(s.cameras.size()); ++c) {
      if (c == cam || !step.cameras[c].truth_px) continue;
      const sim::CameraSpec& o = s.cameras[c];
      EXPECT_LE((*step.cameras[c].truth_px -
                 pinhole(o, sim::camera_rotation_CW(o), o.position_mm, step.F_mm))
                    .norm(),
                kProjectionTolPx)
          << "camera " << c << " step " << step.step;
    }
  }
  EXPECT_GE(compared, n - K - 1) << "the detector should see the tag at (nearly) every moved step";
  // The target was looked at before the trajectory (step 0): through the unmoved camera. The
  // scene's camera reaches MuJoCo as MJCF text (its pose to ~1e-9), the marker's centre is the
  // target: 1e-3 px is far below the 25 px a moved camera would make.
  ASSERT_TRUE(r.cameras[cam].target_truth_px);
  EXPECT_LE(
      (*r.cameras[cam].target_truth_px - pinhole(spec, R_CW, spec.position_mm, s.target_mm)).norm(),
      1e-3);
}

TEST(CameraMotion, JitterIsTheTrialSeeds) {
  Scenario s = load_scenario(testing::kPaperScene);
  s.camera_motions.resize(s.cameras.size());
  s.camera_motions[0].jitter = sim::CameraJitter{0.5, 0.05};
  Cell a(s), b(s);
  const TrialResult r1 = run_trial(a, 0), r2 = run_trial(b, 0);
  ASSERT_EQ(r1.steps.size(), r2.steps.size());
  double moved_px = 0.0;
  for (std::size_t k = 0; k < r1.steps.size(); ++k) {
    for (std::size_t c = 0; c < s.cameras.size(); ++c) {
      EXPECT_EQ(r1.steps[k].cameras[c].truth_px, r2.steps[k].cameras[c].truth_px);
      EXPECT_EQ(r1.steps[k].cameras[c].detected_px, r2.steps[k].cameras[c].detected_px);
    }
    const sim::CameraSpec& spec = s.cameras[0];
    moved_px += (*r1.steps[k].cameras[0].truth_px -
                 pinhole(spec, sim::camera_rotation_CW(spec), spec.position_mm, r1.steps[k].F_mm))
                    .norm();
  }
  // 0.05° of rotation is ~1.3 px at f = 1515 px: the jittered truth is off the still projection.
  EXPECT_GE(moved_px / static_cast<double>(r1.steps.size()), 0.3);
  // Each frame's pose is the one look_camera_pose gives for its seed.
  const sim::CameraPose p =
      look_camera_pose(a.world(), s, trial_seed(s, 0), controller::Look::trajectory(3), 0);
  const sim::CameraPose q =
      look_camera_pose(b.world(), s, trial_seed(s, 0), controller::Look::trajectory(3), 0);
  EXPECT_EQ(p.R_CW, q.R_CW);
  EXPECT_EQ(p.p_WC_mm, q.p_WC_mm);
  const sim::CameraPose t =
      look_camera_pose(a.world(), s, trial_seed(s, 1), controller::Look::trajectory(3), 0);
  EXPECT_NE(p.p_WC_mm, t.p_WC_mm);
}

}  // namespace
}  // namespace sm7::app
