#pragma once
// Shared by the sim tests: a fixture that fails on any MuJoCo warning, and small scenes.
#include <gtest/gtest.h>

#include <string>

#include "sim/scene_spec.hpp"
#include "sim/world.hpp"

namespace sm7::sim::testing {

// Fails the test if MuJoCo raised any warning while it ran (MuJoCo-style strictness).
class NoMujocoWarnings : public ::testing::Test {
 protected:
  void SetUp() override { take_mujoco_warnings(); }
  void TearDown() override {
    for (const auto& w : take_mujoco_warnings()) ADD_FAILURE() << "MuJoCo warning: " << w;
  }
};

// Two cameras 2.2 m in front of the robot, 640 x 480, as a minimal valid scene.
SceneSpec two_camera_scene();

}  // namespace sm7::sim::testing
