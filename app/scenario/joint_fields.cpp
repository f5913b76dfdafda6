#include "app/scenario/joint_fields.hpp"

#include "core/units.hpp"

namespace sm7::app {

Json joints_json(const controller::JointSet& q) {
  return {{"theta1_deg", q.theta1_rad * kDegPerRad},
          {"theta2_deg", q.theta2_rad * kDegPerRad},
          {"d3_mm", q.d3_mm},
          {"theta4_deg", q.theta4_rad * kDegPerRad}};
}

}  // namespace sm7::app
