// Every scenario shipped in scenes/ is a documentation example: each must load and validate.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "app/scenario/scenario.hpp"

namespace sm7::app {
namespace {

namespace fs = std::filesystem;

TEST(ShippedScenes, EveryScenarioLoads) {
  int loaded = 0;
  for (const auto& entry : fs::recursive_directory_iterator(fs::path(SM7_SOURCE_DIR) / "scenes")) {
    if (entry.path().extension() != ".yaml") continue;
    const auto folder = entry.path().parent_path().filename();
    if (folder == "datasets" || folder == "studies")
      continue;  // dataset and sweep specs, not scenarios
    SCOPED_TRACE(entry.path().string());
    const Scenario s = load_scenario(entry.path().string());
    EXPECT_GE(s.cameras.size(), 2u);
    EXPECT_GE(s.trajectory.size(), 3u);
    ++loaded;
  }
  EXPECT_GE(loaded, 1);
}

TEST(ShippedScenes, PaperDefaultSceneIsThePapersSetup) {
  const Scenario s = load_scenario(std::string(SM7_SOURCE_DIR) + "/scenes/paper/no_obstacle.yaml");
  ASSERT_EQ(s.cameras.size(), 3u);  // the paper's pre-study: three cameras
  for (const auto& c : s.cameras) {
    const double distance_mm = (c.position_mm - c.look_at_mm).norm();
    EXPECT_GE(distance_mm, 2000.0) << c.name;  // 2.0 - 2.5 m from the robot
    EXPECT_LE(distance_mm, 2500.0) << c.name;
    EXPECT_EQ(c.width_px, 640);  // Sony XC-ES51: 640 x 480
    EXPECT_EQ(c.height_px, 480);
  }
  EXPECT_EQ(s.trajectory.size(), 21u);  // 21 movement steps
  EXPECT_LE((s.target_mm - Eigen::Vector3d(512.949, -243.686, 132.300)).norm(), 1e-9);  // Table III
}

// The shipped scenarios state what a user would have of every camera (docs/scenarios.md, "What the
// user knows"), each value near the simulated camera's but none its exact value: the focal length
// within 0.5-3 % of the simulated fy (the files give 0.7-2.0 %), the distance within 2 % of the
// camera's to the target (the files: 0.1-1.1 %), the principal point within 10 px of the true one
// (the files: 0 px, the image centre, or cam_left of lens.yaml, 9.4 px).
TEST(ShippedScenes, StateAUsersValuesNotTheSimulatedOnes) {
  int cameras = 0;
  for (const auto& entry : fs::recursive_directory_iterator(fs::path(SM7_SOURCE_DIR) / "scenes")) {
    if (entry.path().extension() != ".yaml") continue;
    const auto folder = entry.path().parent_path().filename();
    if (folder == "datasets" || folder == "studies") continue;
    SCOPED_TRACE(entry.path().string());
    const Scenario s = load_scenario(entry.path().string());
    const auto known = camera_knowledge(s);
    for (std::size_t i = 0; i < s.cameras.size(); ++i) {
      const sim::CameraSpec& c = s.cameras[i];
      const controller::CameraKnowledge& k = known[i];
      ASSERT_TRUE(k.focal_px && k.principal_px && k.distance_mm) << c.name;
      // The simulated camera, computed here: fy of the intrinsics, or (h / 2) / tan(fovy / 2) with
      // the principal point at ((w - 1) / 2, (h - 1) / 2).
      const double fy = c.intrinsics ? c.intrinsics->fy_px
                                     : 0.5 * c.height_px / std::tan(c.fovy_deg * M_PI / 360.0);
      const Eigen::Vector2d principal =
          c.intrinsics ? Eigen::Vector2d(c.intrinsics->cx_px, c.intrinsics->cy_px)
                       : Eigen::Vector2d(0.5 * (c.width_px - 1), 0.5 * (c.height_px - 1));
      const double focal_off = std::abs(*k.focal_px / fy - 1.0);
      EXPECT_GT(focal_off, 0.005) << c.name;
      EXPECT_LT(focal_off, 0.03) << c.name;
      const double distance = (s.target_mm - c.position_mm).norm();
      EXPECT_NE(*k.distance_mm, distance) << c.name;
      EXPECT_LT(std::abs(*k.distance_mm / distance - 1.0), 0.02) << c.name;
      EXPECT_LT((*k.principal_px - principal).norm(), 10.0) << c.name;
      ++cameras;
    }
  }
  EXPECT_GE(cameras, 8);  // no_obstacle 3, minimal 2, lens 3
}

TEST(Regions, TypesCoverTheRightSteps) {
  // Region A: centred on the middle step (10 of 0..20); type 11 covers 11 of 21 steps (52 %).
  EXPECT_EQ(region_steps('A', 1, 21), (std::vector<int>{10}));
  EXPECT_EQ(region_steps('A', 3, 21), (std::vector<int>{9, 10, 11}));
  EXPECT_EQ(region_steps('A', 11, 21).front(), 5);
  EXPECT_EQ(region_steps('A', 11, 21).back(), 15);
  // Region B: ending at the last step before the target.
  EXPECT_EQ(region_steps('B', 1, 21), (std::vector<int>{20}));
  EXPECT_EQ(region_steps('B', 3, 21), (std::vector<int>{18, 19, 20}));
}

}  // namespace
}  // namespace sm7::app
