// One trial's timeline in the simulated cell (app/rig/trial.cpp): a method's calibration looks are
// made before the task on its own copy of the cell, so the calibrated baseline calibrates the
// cameras as they stand before a knock during the trajectory, and a method's result does not depend
// on which methods share the trajectory's looks with it.
#include <gtest/gtest.h>

#include "app/rig/trial.hpp"
#include "app/scenario/scenario.hpp"
#include "sim/camera_motion.hpp"
#include "support_cli.hpp"

namespace sm7::app {
namespace {

// The paper's scene with cam_centre knocked 10 mm along its own x at step `at_step` (none: < 0).
Scenario knocked_scene(int at_step) {
  Scenario s = load_scenario(testing::kPaperScene);
  if (at_step >= 0) {
    s.camera_motions.resize(s.cameras.size());
    s.camera_motions[1].bump = sim::CameraBump{at_step, {{10.0, 0.0, 0.0}, {0.0, 0.0, 0.0}}};
  }
  return s;
}

void expect_same(const TrialResult& a, const TrialResult& b, const std::string& what) {
  EXPECT_EQ(a.status, b.status) << what;
  ASSERT_EQ(a.placement.has_value(), b.placement.has_value()) << what;
  if (a.placement) {
    EXPECT_EQ(a.placement->final_position_mm, b.placement->final_position_mm) << what;
    EXPECT_EQ(a.placement->error_rms_mm, b.placement->error_rms_mm) << what;
  }
  EXPECT_EQ(a.extra_moves, b.extra_moves) << what;
  EXPECT_EQ(a.extra_frames, b.extra_frames) << what;
  EXPECT_EQ(a.unsettled_moves, b.unsettled_moves) << what;
  ASSERT_EQ(a.steps.size(), b.steps.size()) << what;
  for (std::size_t k = 0; k < a.steps.size(); ++k) {
    EXPECT_EQ(a.steps[k].target_estimate_mm, b.steps[k].target_estimate_mm) << what << " " << k;
  }
}

TEST(Timeline, PinholeCalibratesBeforeAKnockDuringTheTrajectory) {
  // Knocked at step 10: the calibration looks and the target look come before the knock, and the
  // trajectory's samples do not enter the placement, so pinhole places exactly where it does on
  // the unknocked scene (the final move starts from the same state: a camera moves no body).
  const Scenario still = knocked_scene(-1), knocked = knocked_scene(10);
  Cell a(still), b(knocked);
  const TrialResult r_still = run_trial_methods(a, 0, {{"pinhole", {}}}).at(0);
  const TrialResult r_knocked = run_trial_methods(b, 0, {{"pinhole", {}}}).at(0);
  ASSERT_TRUE(r_still.placement && r_knocked.placement) << r_knocked.message;
  EXPECT_EQ(r_still.placement->final_position_mm, r_knocked.placement->final_position_mm);
  std::printf("pinhole, cam_centre knocked 10 mm at step 10: placement error (9) %.3f mm\n",
              r_knocked.placement->error_rms_mm);
  EXPECT_EQ(r_knocked.extra_moves, 27);
}

TEST(Timeline, AMethodsResultDoesNotDependOnTheMethodsBesideIt) {
  // compare shares the trajectory's looks; each method's calibration and refinement looks are its
  // own. Each method alone and beside others gives the same result, bit for bit.
  const Scenario s = knocked_scene(10);
  Cell together(s);
  const std::vector<TrialResult> both =
      run_trial_methods(together, 0, {{"refine", {}}, {"pinhole", {}}});
  for (const TrialResult& r : both) {
    Cell alone_cell(s);
    const TrialResult alone =
        run_trial_methods(alone_cell, 0, {controller::MethodChoice{r.method, {}}}).at(0);
    expect_same(alone, r, r.method);
  }
}

}  // namespace
}  // namespace sm7::app
