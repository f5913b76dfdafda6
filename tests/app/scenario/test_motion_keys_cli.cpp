// Bad motion keys (motion: docs/scenarios.md, "A loop that looks while moving") through the real
// CLI: one message naming the file, the key and what was expected; exit 2; no output written. And
// the key when valid loads.
#include <gtest/gtest.h>

#include <filesystem>
#include <ostream>
#include <string>

#include "app/scenario/scenario.hpp"
#include "support_bad_input.hpp"
#include "support_cli.hpp"

namespace sm7::app {
namespace {

using testing::ScratchDir;
namespace fs = std::filesystem;

// The small valid scenario with a top-level `motion` line (empty: none).
std::string with_motion(const std::string& motion) {
  return std::string(testing::kSmallScenario) + (motion.empty() ? "" : "motion: " + motion + "\n");
}

struct Case {
  const char* what;
  const char* motion;
  const char* key;       // must appear in the message
  const char* expected;  // a fragment of the "expected ..." part
};
void PrintTo(const Case& c, std::ostream* os) {
  *os << c.what;
}

class MotionKeyErrors : public ::testing::TestWithParam<Case> {};

TEST_P(MotionKeyErrors, ExitTwoNamingFileAndKeyWithNoOutput) {
  const Case& c = GetParam();
  testing::expect_rejected("run", with_motion(c.motion), c.what, c.key, c.expected);
}

INSTANTIATE_TEST_SUITE_P(
    Cli, MotionKeyErrors,
    ::testing::Values(
        Case{"not a map", "continuous", "motion", "a map"},
        Case{"no mode", "{step_time_ms: 100}", "motion.mode", "missing"},
        Case{"unknown mode", "{mode: fast}", "motion.mode", "settle (stop at every step)"},
        Case{"continuous without a step time", "{mode: continuous}", "motion.step_time_ms",
             "missing"},
        Case{"step time too short", "{mode: continuous, step_time_ms: 5}", "motion.step_time_ms",
             "[10, 60000] ms"},
        Case{"negative step time", "{mode: continuous, step_time_ms: -100}", "motion.step_time_ms",
             "[10, 60000] ms"},
        Case{"NaN step time", "{mode: continuous, step_time_ms: .nan}", "motion.step_time_ms",
             "number"},
        Case{"infinite step time", "{mode: continuous, step_time_ms: .inf}", "motion.step_time_ms",
             "number"},
        Case{"compensate not a boolean", "{mode: continuous, step_time_ms: 100, compensate: 2}",
             "motion.compensate", "true or false"},
        Case{"a step time with settle", "{mode: settle, step_time_ms: 100}", "motion.step_time_ms",
             "no step_time_ms with mode: settle"},
        Case{"compensate with settle", "{mode: settle, compensate: true}", "motion.compensate",
             "no compensate with mode: settle"},
        // The small scenario's cameras state no timing: compensation would have nothing to use.
        Case{"compensate without a stated timing",
             "{mode: continuous, step_time_ms: 100, compensate: true}", "motion.compensate",
             "camera 'front' has no known.timing"},
        Case{"a step time and a speed",
             "{mode: continuous, step_time_ms: 100, tool_speed_mm_s: 50}", "motion.tool_speed_mm_s",
             "either step_time_ms or tool_speed_mm_s, not both"},
        Case{"zero speed", "{mode: continuous, tool_speed_mm_s: 0}", "motion.tool_speed_mm_s",
             "(0, 8000] mm/s"},
        Case{"NaN speed", "{mode: continuous, tool_speed_mm_s: .nan}", "motion.tool_speed_mm_s",
             "number"},
        // The small scenario's tool moves some hundred millimetres over 4 steps: at 0.001 mm/s a
        // step would take days.
        Case{"a speed too slow for the step time's bounds",
             "{mode: continuous, tool_speed_mm_s: 0.001}", "motion.tool_speed_mm_s",
             "lies in [10, 60000] ms"},
        Case{"a speed with settle", "{mode: settle, tool_speed_mm_s: 50}", "motion.tool_speed_mm_s",
             "no tool_speed_mm_s with mode: settle"},
        Case{"unknown key", "{mode: continuous, step_time_ms: 100, speed_mm_s: 5}",
             "motion.speed_mm_s", "known keys"}),
    [](const ::testing::TestParamInfo<Case>& param) {
      return testing::param_name(param.param.what);
    });

// Valid keys load as written; absent is settle.
TEST(MotionKeys, ValidKeysLoad) {
  const ScratchDir dir("motion_keys");
  const auto load = [&](const std::string& name, const std::string& motion) {
    return load_scenario(dir.write(name + ".yaml", with_motion(motion)).string()).motion;
  };
  const MotionSpec none = load("none", "");
  EXPECT_EQ(none.mode, MotionMode::kSettle);
  EXPECT_EQ(load("settle", "{mode: settle}").mode, MotionMode::kSettle);
  // Compensation with every camera's timing stated (cameras[i].known.timing).
  std::string yaml = with_motion("{mode: continuous, step_time_ms: 250, compensate: true}");
  for (const char* res :
       {"    resolution_px: [640, 480]\n  - name: side", "    resolution_px: [640, 480]\ntarget"}) {
    const std::string r(res);
    const std::string head = r.substr(0, r.find('\n') + 1);
    yaml = testing::replace_once(
        yaml, r,
        head + "    known: {timing: {exposure_ms: 1, line_time_us: 0, latency_ms: 5}}\n" +
            r.substr(r.find('\n') + 1));
  }
  const MotionSpec c = load_scenario(dir.write("cont.yaml", yaml).string()).motion;
  EXPECT_EQ(c.mode, MotionMode::kContinuous);
  EXPECT_EQ(c.step_time_ms, 250.0);
  EXPECT_TRUE(c.compensate);
  EXPECT_FALSE(load("plain", "{mode: continuous, step_time_ms: 10}").compensate);

  // A pace stated as the tool's mean speed: the step time that makes the chords between the steps'
  // (1) take (steps - 1) such steps at it, recomputed here from the loaded trajectory.
  const Scenario fast = load_scenario(
      dir.write("speed.yaml", with_motion("{mode: continuous, tool_speed_mm_s: 50}")).string());
  ASSERT_TRUE(fast.motion.tool_speed_mm_s);
  EXPECT_EQ(*fast.motion.tool_speed_mm_s, 50.0);
  double path_mm = 0.0;
  for (std::size_t k = 1; k < fast.trajectory.size(); ++k) {
    path_mm += (controller::forward_kinematics(fast.trajectory[k]) -
                controller::forward_kinematics(fast.trajectory[k - 1]))
                   .norm();
  }
  ASSERT_GT(path_mm, 0.0);
  EXPECT_NEAR(fast.motion.step_time_ms,
              1000.0 * path_mm / (50.0 * static_cast<double>(fast.trajectory.size() - 1)), 1e-9);
}

}  // namespace
}  // namespace sm7::app
