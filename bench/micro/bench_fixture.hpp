#pragma once
// The micro-benchmarks' shared cell: the paper's default scene (scenes/paper/no_obstacle.yaml),
// built once per process, with the robot settled at the middle of the trajectory.
#include <memory>
#include <string>

#include "app/rig/trial.hpp"
#include "app/scenario/scenario.hpp"
#include "sim/robot.hpp"

namespace sm7::bench {

inline constexpr int kMidStep = 10;

struct BenchCell {
  app::Scenario scenario;
  std::unique_ptr<app::Cell> cell;
  std::unique_ptr<sim::SimRobot> robot;
};

// The default scene with the project's render settings (models/sm7.xml: no shadow map, no MSAA).
BenchCell& default_cell();

// The same scene with MuJoCo's default <quality> (4x multisampled off-screen buffer, 4096² shadow
// map): models/sm7.xml copied without its quality override into a temporary models folder.
BenchCell& mujoco_defaults_cell();

}  // namespace sm7::bench
