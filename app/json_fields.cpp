#include "app/json_fields.hpp"

#include <cmath>

namespace sm7::app {

nlohmann::ordered_json to_json_vec(const Eigen::VectorXd& v) {
  nlohmann::ordered_json a = nlohmann::ordered_json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(v[i]);
  return a;
}

nlohmann::ordered_json joints_json(const controller::JointSet& q) {
  constexpr double kDeg = 180.0 / M_PI;
  return {{"theta1_deg", q.theta1_rad * kDeg},
          {"theta2_deg", q.theta2_rad * kDeg},
          {"d3_mm", q.d3_mm},
          {"theta4_deg", q.theta4_rad * kDeg}};
}

}  // namespace sm7::app
