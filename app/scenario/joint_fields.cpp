#include "app/scenario/joint_fields.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <sstream>

#include "app/infra/errors.hpp"
#include "core/units.hpp"

namespace sm7::app {
namespace {

constexpr const char* kJointKeys[] = {"theta1_deg", "theta2_deg", "d3_mm", "theta4_deg"};

std::string deg(double rad) {
  std::ostringstream s;
  s << rad * kDegPerRad;
  return s.str();
}

}  // namespace

Json joints_json(const controller::JointSet& q) {
  return {{"theta1_deg", q.theta1_rad * kDegPerRad},
          {"theta2_deg", q.theta2_rad * kDegPerRad},
          {"d3_mm", q.d3_mm},
          {"theta4_deg", q.theta4_rad * kDegPerRad}};
}

controller::JointSet joints_from_json(const Json& j, const std::string& where) {
  auto fail = [&](const std::string& key, const std::string& expected, const std::string& got) {
    throw UserError(where + (key.empty() ? "" : "." + key) + ": expected " + expected + ", got " +
                    got);
  };
  if (!j.is_object()) {
    fail("", "a joint set {theta1_deg, theta2_deg, d3_mm, theta4_deg} (degrees and mm)",
         std::string(j.type_name()));
  }
  for (const auto& [key, value] : j.items()) {
    if (std::find(std::begin(kJointKeys), std::end(kJointKeys), key) == std::end(kJointKeys))
      fail(key, "one of the known keys (theta1_deg, theta2_deg, d3_mm, theta4_deg)",
           "'" + key + "'");
  }
  double v[4];
  for (int i = 0; i < 4; ++i) {
    const char* key = kJointKeys[i];
    if (!j.contains(key)) fail(key, "a number", "nothing");
    const Json& x = j.at(key);
    if (!x.is_number()) fail(key, "a number", x.dump());
    v[i] = x.get<double>();
    if (!std::isfinite(v[i])) fail(key, "a finite number", std::to_string(v[i]));
  }
  const controller::JointSet q{v[0] / kDegPerRad, v[1] / kDegPerRad, v[2], v[3] / kDegPerRad};
  if (const auto outside = joint_limit_violation(q)) {
    const int i =
        static_cast<int>(std::find(std::begin(kJointKeys), std::end(kJointKeys), outside->key) -
                         std::begin(kJointKeys));
    std::ostringstream got;
    got << v[i];
    fail(outside->key, outside->expected, got.str());
  }
  return q;
}

std::optional<JointLimitViolation> joint_limit_violation(const controller::JointSet& q) {
  const auto lim = controller::sm7_joint_limits();
  auto outside = [&](const char* key, double value, double lo, double hi,
                     bool angle) -> std::optional<JointLimitViolation> {
    if (!(value < lo || value > hi)) return std::nullopt;
    std::ostringstream s;
    if (angle) {
      s << "an angle within the SM7's limits [" << deg(lo) << ", " << deg(hi) << "] degrees";
    } else {
      s << "a stroke within the SM7's limits [" << lo << ", " << hi << "] mm";
    }
    return JointLimitViolation{key, s.str()};
  };
  if (auto o = outside("theta1_deg", q.theta1_rad, lim.theta1_min_rad, lim.theta1_max_rad, true))
    return o;
  if (auto o = outside("theta2_deg", q.theta2_rad, lim.theta2_min_rad, lim.theta2_max_rad, true))
    return o;
  if (auto o = outside("d3_mm", q.d3_mm, lim.d3_min_mm, lim.d3_max_mm, false)) return o;
  return outside("theta4_deg", q.theta4_rad, lim.theta4_min_rad, lim.theta4_max_rad, true);
}

}  // namespace sm7::app
