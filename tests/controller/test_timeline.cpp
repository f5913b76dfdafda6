// One trial's timeline (controller/vision_control_loop.hpp, controller/look.hpp): the loop takes its
// looks in the order calibration -> target -> trajectory -> refinement, and each look sees the
// cameras as they stand at its moment. The synthetic rig knocks a camera by its own clock (after
// a number of looks taken, whatever the loop calls them), so a loop that took a look out of order
// would label it with the wrong moment and these tests would see the wrong pose in it.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cstdio>
#include <string>
#include <utility>

#include "controller/look.hpp"
#include "controller/method_registry.hpp"
#include "controller/trajectory.hpp"
#include "controller/vision_control_loop.hpp"
#include "support_synthetic_rig.hpp"

namespace sm7::controller {
namespace {

using testing::kTargetMm;

const Eigen::Vector3d kStartMm(350.0, 100.0, 250.0);
// The last step stops 3.5 mm before the target, as in test_vision_control_loop.cpp.
const Eigen::Vector3d kApproachMm = kTargetMm + 0.1 * Eigen::Vector3d(-15.0, 20.0, 25.0);
const char* const kMethods[] = {"paper",     "weighted", "refine",
                                "flattened", "pinhole",  "changepoint"};

std::vector<JointSet> trajectory() {
  const Trajectory t = make_trajectory(testing::ik_or_die(kStartMm, 0.4), kApproachMm);
  EXPECT_TRUE(t.ok()) << t.message;
  return t.steps;
}

// What a user of the synthetic cameras knows (flattened needs it): image centre and focal length.
// What a user states of the cameras: a datasheet focal length 3 % long and the principal point a
// few pixels off, as tests/controller/test_methods.cpp states them; never the synthetic exact values.
std::vector<CameraKnowledge> knowledge(const std::vector<testing::PinholeCamera>& cams) {
  std::vector<CameraKnowledge> k;
  for (size_t i = 0; i < cams.size(); ++i) {
    CameraKnowledge c;
    c.name = "cam" + std::to_string(i);
    c.focal_px = 1.03 * cams[i].f_px;
    c.principal_px = Eigen::Vector2d(cams[i].cx_px + 4.0, cams[i].cy_px - 3.0);
    k.push_back(c);
  }
  return k;
}

// Camera 1 knocked: its centre 10 mm along its own x (about 8 px in its image at 2.3 m, f 1800 px).
testing::PinholeCamera knocked_camera_1() {
  testing::PinholeCamera cam = testing::default_pinhole_cameras()[1];
  cam.p_WC_mm += cam.R_CW.transpose() * Eigen::Vector3d(10.0, 0.0, 0.0);
  return cam;
}

struct TimelineRun {
  LoopResult loop;
  std::vector<Look> asked;  // the looks the rig was asked for, in order
  double error_mm = NAN;    // (9)
};

// One noise-free run of `method`; knock_after >= 0: camera 1 knocked after that many looks.
TimelineRun run(const char* method, int knock_after = -1) {
  const auto cams = testing::default_pinhole_cameras();
  testing::SyntheticRobot robot;
  testing::SyntheticRig rig(robot, cams);
  if (knock_after >= 0) rig.knock(1, knock_after, knocked_camera_1());
  const auto m = make_method({method, {}}, knowledge(cams));
  LoopOptions options;
  options.method = m.get();
  TimelineRun r;
  r.loop = VisionControlLoop(robot, rig, options).run(trajectory());
  r.asked = rig.looks();
  if (r.loop.final_mm) r.error_mm = placement_error_rms_mm(*r.loop.final_mm, kTargetMm);
  std::printf("[%s] camera 1 knocked after %d looks: %s, placement error (9) %.6f mm\n", method,
              knock_after, to_string(r.loop.status), r.error_mm);
  return r;
}

// The timeline written out for a run with n_cal calibration and n_ref refinement looks.
std::vector<Look> timeline(int n_cal, int n_steps, int n_ref) {
  std::vector<Look> t;
  for (int i = 0; i < n_cal; ++i) t.push_back(Look::calibration(i));
  t.push_back(Look::target());
  for (int k = 0; k < n_steps; ++k) t.push_back(Look::trajectory(k));
  for (int r = 0; r < n_ref; ++r) t.push_back(Look::refinement(r));
  return t;
}

TEST(Look, TimelineOrderAndFromStep) {
  // Calibration before the target look, the target look before step 0, the last step before
  // refinement round 0; within a kind by index.
  const std::vector<Look> t = timeline(3, 4, 2);
  for (size_t i = 1; i < t.size(); ++i) EXPECT_LT(t[i - 1], t[i]) << i;
  // A bump at step K: from step K on and every refinement look; the target look only for K = 0;
  // a calibration look never.
  for (int K : {0, 2}) {
    EXPECT_FALSE(Look::calibration(0).from_step(K));
    EXPECT_FALSE(Look::calibration(100).from_step(K));
    EXPECT_EQ(Look::target().from_step(K), K == 0);
    for (int k = 0; k < 4; ++k) EXPECT_EQ(Look::trajectory(k).from_step(K), k >= K) << k;
    EXPECT_TRUE(Look::refinement(0).from_step(K));
  }
}

// Every look of `r` saw camera q as it stood at its moment: knocked when `knock_after` or more
// looks came before it on the timeline. The pixels are the synthetic cameras' projections, written
// out again here (PinholeCamera::project of the robot's exact tool point); equal to rounding.
void expect_poses_of_their_moments(const TimelineRun& r, int knock_after, const char* what) {
  const auto cams = testing::default_pinhole_cameras();
  const testing::PinholeCamera moved = knocked_camera_1();
  const int n_cal = static_cast<int>(r.loop.calibration.size());
  const int n_steps = static_cast<int>(r.loop.steps.size());
  const int n_ref = static_cast<int>(r.loop.refinements.size());
  const std::vector<Look> expected = timeline(n_cal, n_steps, n_ref);
  ASSERT_EQ(r.asked, expected) << what;
  auto camera_at = [&](int q, int position) {
    return q == 1 && knock_after >= 0 && position >= knock_after ? moved : cams[q];
  };
  // Position on the timeline: calibration i at i, the target at n_cal, step k at n_cal + 1 + k,
  // refinement r at n_cal + 1 + n_steps + r.
  int position = 0;
  int compared = 0;
  for (const auto* records : {&r.loop.calibration, &r.loop.steps, &r.loop.refinements}) {
    if (records == &r.loop.steps) ++position;  // the target look
    for (const StepRecord& rec : *records) {
      EXPECT_EQ(rec.look, expected[static_cast<size_t>(position)]) << what;
      const Eigen::Vector3d tool = forward_kinematics(rec.encoders);  // exact encoders
      for (int q = 0; q < 3; ++q) {
        const testing::PinholeCamera cam = camera_at(q, position);
        const Eigen::Vector2d px = cam.project(tool);
        const auto& seen = rec.cameras.at(static_cast<size_t>(q)).pixel;
        ASSERT_EQ(seen.has_value(), cam.in_image(px)) << what << " look " << position;
        if (seen) {
          EXPECT_LT((*seen - px).norm(), 1e-9) << what << " camera " << q << " look " << position;
          ++compared;
        }
      }
      ++position;
    }
  }
  for (int q = 0; q < 3; ++q) {
    const Eigen::Vector2d px = camera_at(q, n_cal).project(kTargetMm);
    ASSERT_TRUE(r.loop.cameras[q].target_px) << what;
    EXPECT_LT((*r.loop.cameras[q].target_px - px).norm(), 1e-9) << what << " target, camera " << q;
  }
  EXPECT_GE(compared, 3 * n_steps) << what;  // every camera sees the tool at every step here
}

TEST(Timeline, EveryMethodsLooksSeeThePoseOfTheirMoment) {
  // Each method, camera 1 knocked in each phase: halfway through the calibration looks (for a
  // method without any: before the target look), at the target look, at trajectory step 3 (early)
  // and 17 (late), and after the first refinement look (without refinement looks: after the last
  // step). Each look sees camera 1 as it stands at its moment, and the looks come in the
  // timeline's order.
  for (const char* method : kMethods) {
    const TimelineRun still = run(method);
    ASSERT_TRUE(still.loop.ok()) << method << ": " << still.loop.message;
    expect_poses_of_their_moments(still, -1, method);
    const int n_cal = static_cast<int>(still.loop.calibration.size());
    const int n_steps = static_cast<int>(still.loop.steps.size());
    const bool refines = !still.loop.refinements.empty();
    for (const auto& [phase, knock] :
         std::vector<std::pair<std::string, int>>{{"calibration", n_cal / 2},
                                                  {"target look", n_cal},
                                                  {"trajectory step 3", n_cal + 1 + 3},
                                                  {"trajectory step 17", n_cal + 1 + 17},
                                                  {"refinement", n_cal + 1 + n_steps + refines}}) {
      const std::string what = std::string(method) + ", knocked at " + phase;
      expect_poses_of_their_moments(run(method, knock), knock, what.c_str());
    }
  }
}

TEST(Timeline, CalibrationLooksComeBeforeTheTargetLook) {
  // The calibrated baseline's calibration is before the task, as a calibrated cell makes it: every
  // calibration look is asked for before the target look, and the target look before any move of
  // the trajectory.
  const TimelineRun r = run("pinhole");
  ASSERT_EQ(r.loop.calibration.size(), 27u);
  const auto target = std::find(r.asked.begin(), r.asked.end(), Look::target());
  ASSERT_NE(target, r.asked.end());
  EXPECT_EQ(target - r.asked.begin(), 27);
  for (auto it = r.asked.begin(); it != target; ++it) EXPECT_EQ(it->kind, LookKind::kCalibration);
  for (auto it = target + 1; it != r.asked.end(); ++it) EXPECT_EQ(it->kind, LookKind::kTrajectory);
}

TEST(Timeline, PinholeKeepsItsCalibrationThroughAKnockAfterTheTargetLook) {
  // Noise-free pinholes: calibrated from its grid and with the target seen before the knock,
  // pinhole places exactly (to rounding, as PinholeCalibratesOnAGridAndTriangulates) whenever the
  // knock comes after the target look: it does not use the trajectory's samples. Knocked at the
  // target look, its calibration of camera 1 no longer goes with camera 1's target pixel (about 8
  // px off): it misses by millimetres (measured 2.78 mm; printed).
  const TimelineRun still = run("pinhole");
  ASSERT_TRUE(still.loop.ok());
  EXPECT_LT(still.error_mm, 1e-6);
  for (int k : {0, 3, 10, 17, 20}) {
    const TimelineRun knocked = run("pinhole", 27 + 1 + k);
    ASSERT_TRUE(knocked.loop.ok()) << k;
    EXPECT_LT(knocked.error_mm, 1e-6) << "knocked at step " << k;
  }
  const TimelineRun at_target = run("pinhole", 27);
  ASSERT_TRUE(at_target.loop.ok());
  EXPECT_GT(at_target.error_mm, 1.0);
}

}  // namespace
}  // namespace sm7::controller
