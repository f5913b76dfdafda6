#pragma once
// How a joint set is spelled in every file the project reads or writes: theta1_deg, theta2_deg,
// d3_mm, theta4_deg (degrees and millimetres; in memory the controller's radians and mm).
#include "app/infra/json_util.hpp"
#include "controller/sm7_kinematics.hpp"

namespace sm7::app {

// {"theta1_deg", "theta2_deg", "d3_mm", "theta4_deg"}
Json joints_json(const controller::JointSet& q);

}  // namespace sm7::app
