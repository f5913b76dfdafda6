#pragma once
// The scenario key of a loop that looks while moving (docs/scenarios.md, "A loop that looks while
// moving"):
//   motion: {mode: settle | continuous, step_time_ms: T, compensate: true | false}
// read strictly. Absent, or mode settle: the robot stops and settles at every step before the
// cameras look (the paper's loop). continuous: the servo follows the trajectory without stopping,
// its setpoint passing step k at k·T ms after it leaves step 0, and every camera looks at its own
// frame rate (cameras[i].timing); compensate: the loop pairs each sample with the encoders
// interpolated to its mid-exposure time instead of the encoders read with the frame.
#include "app/scenario/yaml_reader.hpp"

namespace sm7::app {

enum class MotionMode { kSettle, kContinuous };

// motion.step_time_ms lies in [kMinStepTimeMs, kMaxStepTimeMs]: below 10 ms a step spans fewer
// than ten physics steps (1 ms each), far beyond what the drives follow; a minute a step is no
// motion to speak of.
inline constexpr double kMinStepTimeMs = 10.0;
inline constexpr double kMaxStepTimeMs = 60000.0;

struct MotionSpec {
  MotionMode mode = MotionMode::kSettle;
  double step_time_ms = 0.0;  // continuous: the setpoint passes step k at k · step_time_ms
  bool compensate = false;    // continuous: encoders interpolated to each sample's mid-exposure
  bool continuous() const { return mode == MotionMode::kContinuous; }
};

// The motion key (a map); fails naming the key and what was expected.
MotionSpec read_motion(const YamlValue& motion);

}  // namespace sm7::app
