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
  const MotionSpec c = load("cont", "{mode: continuous, step_time_ms: 250, compensate: true}");
  EXPECT_EQ(c.mode, MotionMode::kContinuous);
  EXPECT_EQ(c.step_time_ms, 250.0);
  EXPECT_TRUE(c.compensate);
  EXPECT_FALSE(load("plain", "{mode: continuous, step_time_ms: 10}").compensate);
}

}  // namespace
}  // namespace sm7::app
