// The target's camera coordinates: observed (the target tag rendered and detected before the motion)
// or `projection` (ground truth plus the stated noise). Both agree with the ground truth to within the
// detector's accuracy and the noise, and both let the loop place the robot.
#include <gtest/gtest.h>

#include "app/rig/trial.hpp"
#include "app/scenario/scenario.hpp"

namespace sm7::app {
namespace {

TEST(TargetPixels, ObservedAndProjectedAgreeWithGroundTruth) {
  Scenario s = load_scenario(std::string(SM7_SOURCE_DIR) + "/scenes/paper/no_obstacle.yaml");
  for (const TargetPixels mode : {TargetPixels::kObserved, TargetPixels::kProjection}) {
    SCOPED_TRACE(mode == TargetPixels::kObserved ? "observed" : "projection");
    s.target_pixels = mode;
    Cell cell(s);
    const TrialResult trial = run_trial(cell, 0);
    for (const TrialCamera& c : trial.cameras) {
      ASSERT_TRUE(c.target_px.has_value()) << c.name;
      ASSERT_TRUE(c.target_truth_px.has_value()) << c.name;
      const double error = (*c.target_px - *c.target_truth_px).norm();
      // Observed: the detector's centre error on renders is <= 0.2 px (render_test_detector_accuracy);
      // projection: 0.035 px per axis of Gaussian noise, so 0.25 px is > 5 sigma.
      EXPECT_LT(error, 0.25) << c.name;
      EXPECT_GT(error, 0.0) << "noise or detection leaves some error";
    }
    EXPECT_EQ(trial.status, controller::LoopStatus::kPlaced);
  }
}

}  // namespace
}  // namespace sm7::app
