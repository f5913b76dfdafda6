#include "app/scenario/motion_keys.hpp"

#include <string>

namespace sm7::app {

MotionSpec read_motion(const YamlValue& motion) {
  if (!motion.is_map()) motion.fail("a map {mode: settle | continuous, step_time_ms, compensate}");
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
    for (const char* key : {"step_time_ms", "compensate"}) {
      if (motion.has(key)) motion.at(key).fail("no " + std::string(key) + " with mode: settle");
    }
  } else {
    m.step_time_ms =
        motion.at("step_time_ms").number_in(kMinStepTimeMs, kMaxStepTimeMs, false, false, "ms");
    if (const auto c = motion.find("compensate")) m.compensate = c->boolean();
  }
  motion.expect_no_other_keys();
  return m;
}

}  // namespace sm7::app
