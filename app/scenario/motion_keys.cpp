#include "app/scenario/motion_keys.hpp"

#include <string>

#include "app/infra/format.hpp"

namespace sm7::app {

double tool_path_mm(const std::vector<controller::JointSet>& trajectory) {
  double length = 0.0;
  for (std::size_t k = 1; k < trajectory.size(); ++k) {
    length += (controller::forward_kinematics(trajectory[k]) -
               controller::forward_kinematics(trajectory[k - 1]))
                  .norm();
  }
  return length;
}

MotionSpec read_motion(const YamlValue& motion,
                       const std::vector<controller::JointSet>& trajectory) {
  if (!motion.is_map()) {
    motion.fail("a map {mode: settle | continuous, step_time_ms or tool_speed_mm_s, compensate}");
  }
  MotionSpec m;
  const std::string mode = motion.at("mode").string();
  if (mode == "settle") {
    m.mode = MotionMode::kSettle;
  } else if (mode == "continuous") {
    m.mode = MotionMode::kContinuous;
  } else {
    motion.at("mode").fail("settle (stop at every step) or continuous (look while moving)");
  }
  if (!m.continuous()) {
    // Nothing else means anything to a loop that stops: refused rather than ignored.
    for (const char* key : {"step_time_ms", "tool_speed_mm_s", "compensate"}) {
      if (motion.has(key)) motion.at(key).fail("no " + std::string(key) + " with mode: settle");
    }
  } else {
    const auto step = motion.find("step_time_ms");
    const auto speed = motion.find("tool_speed_mm_s");
    if (step && speed) speed->fail("either step_time_ms or tool_speed_mm_s, not both");
    if (speed) {
      // The pace the mean speed asks for, inside the step time's bounds.
      const double v = speed->number_in(0.0, kMaxToolSpeedMmS, true, false, "mm/s");
      const double path = tool_path_mm(trajectory);
      const auto gaps = static_cast<double>(trajectory.size()) - 1.0;
      const double t_ms = gaps > 0.0 ? 1000.0 * path / (gaps * v) : 0.0;
      if (!(t_ms >= kMinStepTimeMs && t_ms <= kMaxStepTimeMs)) {
        speed->fail("a speed whose step time, the tool's path of " + fixed(path, 1) + " mm over " +
                    std::to_string(trajectory.size() - 1) + " steps at it, lies in [" +
                    exact(kMinStepTimeMs) + ", " + exact(kMaxStepTimeMs) + "] ms (it gives " +
                    fixed(t_ms, 1) + " ms)");
      }
      m.step_time_ms = t_ms;
      m.tool_speed_mm_s = v;
    } else {
      // Neither: the step time is missing (at() says so).
      m.step_time_ms =
          motion.at("step_time_ms").number_in(kMinStepTimeMs, kMaxStepTimeMs, false, false, "ms");
    }
    if (const auto c = motion.find("compensate")) m.compensate = c->boolean();
  }
  motion.expect_no_other_keys();
  return m;
}

}  // namespace sm7::app
