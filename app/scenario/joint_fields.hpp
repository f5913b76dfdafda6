#pragma once
// How a joint set is spelled in every file the project reads or writes: theta1_deg, theta2_deg,
// d3_mm, theta4_deg (degrees and millimetres; in memory the controller's radians and mm).
#include <optional>
#include <string>

#include "app/infra/json_util.hpp"
#include "controller/sm7_kinematics.hpp"

namespace sm7::app {

// {"theta1_deg", "theta2_deg", "d3_mm", "theta4_deg"}
Json joints_json(const controller::JointSet& q);

// The inverse of joints_json, as a scenario file's joint set is read (degrees / kDegPerRad): an
// object with exactly those four finite numbers, inside the SM7's limits. Anything else is a
// UserError "<where>.<key>: expected ..., got ..." (as a scenario file's key path).
controller::JointSet joints_from_json(const Json& j, const std::string& where);

// The first joint of q outside the SM7's limits (controller::sm7_joint_limits): its key
// ("theta2_deg") and what was expected there ("an angle within the SM7's limits [-145, 145]
// degrees"); nullopt when q is inside them.
struct JointLimitViolation {
  std::string key;
  std::string expected;
};
std::optional<JointLimitViolation> joint_limit_violation(const controller::JointSet& q);

}  // namespace sm7::app
