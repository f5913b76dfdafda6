#pragma once
// From a scenario to the simulator: the scene to build, and joint sets in the sim's vector form.
#include <string>

#include "app/scenario/scenario.hpp"
#include "controller/sm7_kinematics.hpp"
#include "sim/robot.hpp"
#include "sim/scene_spec.hpp"

namespace sm7::app {

// The scenario's cameras, plus one obstacle body per (obstacle rule, camera it hides from).
sim::SceneSpec scene_spec_for(const Scenario& s);

// The mocap body of obstacle rule `rule` for camera `camera`.
std::string obstacle_body_name(int rule, const std::string& camera);

inline sim::JointVector to_sim(const controller::JointSet& q) {
  return {q.theta1_rad, q.theta2_rad, q.d3_mm, q.theta4_rad};
}
inline controller::JointSet from_sim(const sim::JointVector& v) {
  return {v[0], v[1], v[2], v[3]};
}

}  // namespace sm7::app
