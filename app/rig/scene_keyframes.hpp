#pragma once
// The scene of a scenario as its run sees it, step by step, as MJCF keyframes: MuJoCo's viewer
// lists them, and loading one shows the robot and the obstacles at that trajectory step.
#include <string>
#include <vector>

#include <Eigen/Core>

#include "app/scenario/scenario.hpp"
#include "sim/scene_builder.hpp"

namespace sm7::app {

struct SceneKeyframes {
  std::string xml;                     // a <keyframe> element with one <key> per step
  std::vector<Eigen::Vector3d> P_mm;   // the tool point P (simulated) at each step
  int unsettled = 0;                   // moves that did not settle
};

// Drives the scenario's robot through physics to each trajectory step in turn, as `run` does,
// places the obstacles as `run` places them when it observes the tool there
// (place_scenario_obstacles) and records the state: key "step_NN" with qpos, ctrl, and every mocap
// body's mpos and mquat.
SceneKeyframes trajectory_keyframes(const Scenario& scenario);

// scene.xml of `files` with the keyframes added before its closing </mujoco>.
void add_keyframes(sim::SceneFiles& files, const std::string& keyframe_xml);

}  // namespace sm7::app
