#pragma once
// JSON spellings shared by every output file, so a field has one name and one unit everywhere.
#include <nlohmann/json.hpp>

#include <Eigen/Core>

#include "controller/sm7_kinematics.hpp"

namespace sm7::app {

nlohmann::ordered_json to_json_vec(const Eigen::VectorXd& v);
inline nlohmann::ordered_json to_json_vec(const Eigen::Vector3d& v) {
  return to_json_vec(Eigen::VectorXd(v));
}
inline nlohmann::ordered_json to_json_vec(const Eigen::Vector2d& v) {
  return to_json_vec(Eigen::VectorXd(v));
}
// {"theta1_deg", "theta2_deg", "d3_mm", "theta4_deg"}
nlohmann::ordered_json joints_json(const controller::JointSet& q);

inline constexpr const char* kPixelConvention =
    "centre of pixel (0, 0) at (0.0, 0.0); x right, y down; row 0 is the top of the image";

}  // namespace sm7::app
