// The paper's obstacle conditions, rendered end to end: for region A types 1-11 and region B types
// 1-3 (and no obstacle), the steps at which each camera got no vision data are exactly the steps the
// condition's obstacle covers. "No data" is decided by rendering and the detector finding nothing:
// the obstacles are real bodies placed across the lines of sight.
#include <gtest/gtest.h>

#include "app/rig/trial.hpp"
#include "app/scenario/paper_conditions.hpp"
#include "app/scenario/scenario.hpp"
#include "sim/world.hpp"

namespace sm7::app {
namespace {

TEST(ObstacleMissingSteps, EqualTheConditionsSpecification) {
  const Scenario base =
      load_scenario(std::string(SM7_SOURCE_DIR) + "/scenes/paper/no_obstacle.yaml");
  const auto conditions = paper_conditions(base);
  ASSERT_EQ(conditions.size(), 15u);  // none, A1..A11, B1..B3
  for (const PaperCondition& c : conditions) {
    SCOPED_TRACE(c.name);
    Cell cell(c.scenario);
    const TrialResult trial = run_trial(cell, 0);
    const std::vector<int> expected =
        c.region == '-' ? std::vector<int>{} : region_steps(c.region, c.type, 21);
    ASSERT_EQ(trial.cameras.size(), 3u);
    for (const TrialCamera& camera : trial.cameras) {
      EXPECT_EQ(camera.missing_steps, expected) << camera.name;
      EXPECT_EQ(camera.samples_used, 21 - static_cast<int>(expected.size()));
    }
    // The ground truth agrees: at hidden steps the tag's centre is behind an obstacle for every camera.
    for (const TrialStep& step : trial.steps) {
      const bool hidden = std::find(expected.begin(), expected.end(), step.step) != expected.end();
      for (const StepCamera& cam : step.cameras) EXPECT_EQ(cam.truth_visible, !hidden);
    }
    EXPECT_EQ(trial.status, controller::LoopStatus::kPlaced);
  }
  EXPECT_TRUE(sim::take_mujoco_warnings().empty());
}

TEST(ObstacleMissingSteps, AnObstacleForOneCameraHidesTheTagFromThatCameraOnly) {
  Scenario s = load_scenario(std::string(SM7_SOURCE_DIR) + "/scenes/paper/no_obstacle.yaml");
  ObstacleRule rule;
  rule.steps = {4, 5, 6};
  rule.cameras = {"cam_centre"};
  s.obstacles = {rule};
  Cell cell(s);
  const TrialResult trial = run_trial(cell, 0);
  for (const TrialCamera& camera : trial.cameras) {
    const auto expected =
        camera.name == "cam_centre" ? std::vector<int>{4, 5, 6} : std::vector<int>{};
    EXPECT_EQ(camera.missing_steps, expected) << camera.name;
  }
}

}  // namespace
}  // namespace sm7::app
