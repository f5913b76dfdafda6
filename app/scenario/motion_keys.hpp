#pragma once
// The scenario key of a loop that looks while moving (docs/scenarios.md, "A loop that looks while
// moving"):
//   motion: {mode: settle | continuous, step_time_ms: T | tool_speed_mm_s: v, compensate: true | false}
// read strictly. Absent, or mode settle: the robot stops and settles at every step before the
// cameras look (the paper's loop). continuous: the servo follows the trajectory without stopping,
// its setpoint passing step k at k·T ms after it leaves step 0, and every camera looks at its own
// frame rate (cameras[i].timing); compensate: the loop pairs each sample with the encoders
// interpolated to its mid-exposure time instead of the encoders read with the frame. tool_speed_mm_s
// states the pace as the tool's mean speed instead: T = (the tool's path through the steps, the
// chords between their (1)) / ((steps − 1) · v).
#include <optional>
#include <vector>

#include "app/scenario/yaml_reader.hpp"
#include "controller/sm7_kinematics.hpp"

namespace sm7::app {

enum class MotionMode { kSettle, kContinuous };

// motion.step_time_ms lies in [kMinStepTimeMs, kMaxStepTimeMs]: below 10 ms a step spans fewer
// than ten physics steps (1 ms each), far beyond what the drives follow; a minute a step is no
// motion to speak of.
inline constexpr double kMinStepTimeMs = 10.0;
inline constexpr double kMaxStepTimeMs = 60000.0;

// motion.tool_speed_mm_s lies in (0, kMaxToolSpeedMmS]: ten times the SM7's fastest drive (800
// mm/s, sim/robot.hpp); the step time it gives must lie in the bounds above.
inline constexpr double kMaxToolSpeedMmS = 8000.0;

struct MotionSpec {
  MotionMode mode = MotionMode::kSettle;
  double step_time_ms = 0.0;  // continuous: the setpoint passes step k at k · step_time_ms
  bool compensate = false;    // continuous: encoders interpolated to each sample's mid-exposure
  std::optional<double> tool_speed_mm_s;  // when the file gave the pace as the tool's mean speed
  bool continuous() const { return mode == MotionMode::kContinuous; }
};

// The length of the tool's path through the trajectory's steps: the chords between their (1), mm.
double tool_path_mm(const std::vector<controller::JointSet>& trajectory);

// The motion key (a map) of a scenario whose trajectory is `trajectory`; fails naming the key and
// what was expected.
MotionSpec read_motion(const YamlValue& motion,
                       const std::vector<controller::JointSet>& trajectory);

}  // namespace sm7::app
