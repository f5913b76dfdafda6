// Bad sensor-timing keys (cameras[i].timing: docs/scenarios.md, "Sensor timing") through the real
// CLI: one message naming the file, the key and what was expected; exit 2; no output written. And
// the keys when valid are read as written, every key left out taking sim/sensor_timing.hpp's default.
#include <gtest/gtest.h>

#include <filesystem>
#include <ostream>
#include <string>

#include "app/scenario/scenario.hpp"
#include "app/scenario/sensor_timing_keys.hpp"
#include "support_bad_input.hpp"
#include "support_cli.hpp"

namespace sm7::app {
namespace {

using testing::ScratchDir;
namespace fs = std::filesystem;

// The small valid scenario (two cameras of 640 x 480) with `timing` as keys of camera `side`.
std::string with_timing(const std::string& timing) {
  return testing::replace_once(testing::kSmallScenario, "target:\n", timing + "\ntarget:\n");
}

struct Case {
  const char* what;
  const char* timing;
  const char* key;       // must appear in the message
  const char* expected;  // a fragment of the "expected ..." part
};
// What ctest's test list shows of a case (gtest prints a type it does not know as its bytes).
void PrintTo(const Case& c, std::ostream* os) {
  *os << c.what;
}

class SensorTimingErrors : public ::testing::TestWithParam<Case> {};

TEST_P(SensorTimingErrors, ExitTwoNamingFileAndKeyWithNoOutput) {
  const Case& c = GetParam();
  testing::expect_rejected("run", with_timing(c.timing), c.what, c.key, c.expected);
  // `render` reads the scenario through the same loader; it is checked on one case.
  if (std::string(c.what) == "rolling readout longer than the period")
    testing::expect_rejected("render", with_timing(c.timing), c.what, c.key, c.expected,
                             "--step 0");
}

// The readout cases at 30 Hz (period 1000 / 30 = 33.333 ms) and 480 rows: a line time of 70 us
// reads the last row 479 x 0.070 = 33.53 ms after the first; 60 us with a 5 ms exposure ends the
// last row at 28.74 + 5 = 33.74 ms (both longer than the period; 60 us with 4 ms, 32.74 ms, loads
// below).
INSTANTIATE_TEST_SUITE_P(
    Cli, SensorTimingErrors,
    ::testing::Values(Case{"negative exposure", "    timing: {exposure_ms: -1}",
                           "cameras[1].timing.exposure_ms", "[0, 10000] ms"},
                      Case{"NaN exposure", "    timing: {exposure_ms: .nan}",
                           "cameras[1].timing.exposure_ms", "finite number"},
                      Case{"infinite line time", "    timing: {line_time_us: .inf}",
                           "cameras[1].timing.line_time_us", "finite number"},
                      Case{"negative line time", "    timing: {line_time_us: -0.5}",
                           "cameras[1].timing.line_time_us", "[0, 1e+06] us"},
                      Case{"negative latency", "    timing: {latency_ms: -2}",
                           "cameras[1].timing.latency_ms", "[0, 10000] ms"},
                      Case{"infinite latency", "    timing: {latency_ms: .inf}",
                           "cameras[1].timing.latency_ms", "finite number"},
                      Case{"negative encoder latency", "    timing: {encoder_latency_ms: -0.1}",
                           "cameras[1].timing.encoder_latency_ms", "[0, 10000] ms"},
                      Case{"NaN encoder latency", "    timing: {encoder_latency_ms: .nan}",
                           "cameras[1].timing.encoder_latency_ms", "finite number"},
                      Case{"zero frame rate", "    timing: {frame_rate_hz: 0}",
                           "cameras[1].timing.frame_rate_hz", "(0, 10000] Hz"},
                      Case{"negative frame rate", "    timing: {frame_rate_hz: -30}",
                           "cameras[1].timing.frame_rate_hz", "(0, 10000] Hz"},
                      Case{"absurd frame rate", "    timing: {frame_rate_hz: 1e6}",
                           "cameras[1].timing.frame_rate_hz", "(0, 10000] Hz"},
                      Case{"zero subframes", "    timing: {subframes: 0}",
                           "cameras[1].timing.subframes", "whole number in [1, 256]"},
                      Case{"too many subframes", "    timing: {subframes: 257}",
                           "cameras[1].timing.subframes", "whole number in [1, 256]"},
                      Case{"fractional subframes", "    timing: {subframes: 2.5}",
                           "cameras[1].timing.subframes", "whole number"},
                      Case{"zero band rows", "    timing: {band_rows: 0}",
                           "cameras[1].timing.band_rows", "whole number in [1, 8192]"},
                      Case{"too many band rows", "    timing: {band_rows: 8193}",
                           "cameras[1].timing.band_rows", "whole number in [1, 8192]"},
                      Case{"exposure longer than the period",
                           "    timing: {frame_rate_hz: 100, exposure_ms: 10.5}",
                           "cameras[1].timing.exposure_ms", "no longer than the frame period"},
                      Case{"exposure longer than the default period",
                           "    timing: {exposure_ms: 34}", "cameras[1].timing.exposure_ms",
                           "1000 / frame_rate_hz = 33.3333 ms"},
                      Case{"rolling readout longer than the period",
                           "    timing: {line_time_us: 70}", "cameras[1].timing.line_time_us",
                           "readout fits the frame period"},
                      Case{"rolling readout and exposure longer than the period",
                           "    timing: {line_time_us: 60, exposure_ms: 5}",
                           "cameras[1].timing.line_time_us", "= 33.74 ms, longer than"},
                      Case{"timing unknown key", "    timing: {shutter: rolling}",
                           "cameras[1].timing.shutter", "known keys"},
                      Case{"timing not a map", "    timing: 8", "cameras[1].timing", "a map"},
                      Case{"timing duplicated key", "    timing: {exposure_ms: 1, exposure_ms: 2}",
                           "exposure_ms", "each key once"}),
    [](const ::testing::TestParamInfo<Case>& param) {
      return testing::param_name(param.param.what);
    });

// A scenario file's cameras, loaded in-process.
Scenario load(const ScratchDir& dir, const std::string& name, const std::string& yaml) {
  return load_scenario(dir.write(name + ".yaml", yaml).string());
}

void expect_defaults(const sim::SensorTiming& t) {
  const sim::SensorTiming d;
  EXPECT_EQ(t.exposure_ms, 0.0);
  EXPECT_EQ(t.line_time_us, 0.0);
  EXPECT_EQ(t.latency_ms, 0.0);
  EXPECT_EQ(t.encoder_latency_ms, 0.0);
  EXPECT_EQ(t.frame_rate_hz, d.frame_rate_hz);
  EXPECT_EQ(t.subframes, sim::kDefaultSubframes);
  EXPECT_EQ(t.band_rows, sim::kDefaultBandRows);
  EXPECT_TRUE(t.instantaneous());
}

// No block (and an empty one): every camera an instantaneous global shutter, the still frame.
TEST(SensorTimingKeys, AbsentOrEmptyBlockIsTheDefaults) {
  const ScratchDir dir("timing_defaults");
  for (const std::string& yaml :
       {std::string(testing::kSmallScenario), with_timing("    timing: {}")}) {
    const Scenario s = load(dir, "defaults", yaml);
    ASSERT_EQ(s.timing.size(), 2u);
    for (int i = 0; i < 2; ++i) {
      SCOPED_TRACE(i);
      expect_defaults(sensor_timing(s, i));
    }
  }
}

// Every key read as written and only on its camera; a frame that just fits its period loads
// (60 us and 4 ms: 479 x 0.060 + 4 = 32.74 ms of 33.333).
TEST(SensorTimingKeys, EveryKeyReadOnItsCamera) {
  const ScratchDir dir("timing_keys");
  const Scenario s =
      load(dir, "keys",
           with_timing("    timing: {exposure_ms: 4, line_time_us: 60, latency_ms: 12.5,\n"
                       "             encoder_latency_ms: 1.5, frame_rate_hz: 30, subframes: 16,\n"
                       "             band_rows: 4}"));
  ASSERT_EQ(s.timing.size(), 2u);
  expect_defaults(s.timing[0]);
  const sim::SensorTiming& t = s.timing[1];
  EXPECT_EQ(t.exposure_ms, 4.0);
  EXPECT_EQ(t.line_time_us, 60.0);
  EXPECT_EQ(t.latency_ms, 12.5);
  EXPECT_EQ(t.encoder_latency_ms, 1.5);
  EXPECT_EQ(t.frame_rate_hz, 30.0);
  EXPECT_EQ(t.subframes, 16);
  EXPECT_EQ(t.band_rows, 4);
  EXPECT_NEAR(t.frame_span_ms(480), 479 * 0.060 + 4.0, 1e-12);
  // One key alone leaves the others at their defaults; an exposure of exactly the period fits.
  const Scenario one =
      load(dir, "one", with_timing("    timing: {frame_rate_hz: 50, exposure_ms: 20}"));
  EXPECT_EQ(one.timing[1].exposure_ms, 20.0);
  EXPECT_EQ(one.timing[1].line_time_us, 0.0);
  EXPECT_EQ(one.timing[1].subframes, sim::kDefaultSubframes);
  EXPECT_EQ(one.timing[1].band_rows, sim::kDefaultBandRows);
}

// The readout check uses the camera's own height: 70 us fits a 240-row camera at 30 Hz
// (239 x 0.070 = 16.7 ms) though not a 480-row one (refused above).
TEST(SensorTimingKeys, TheReadoutIsTheCamerasOwnHeight) {
  const ScratchDir dir("timing_height");
  const std::string yaml =
      testing::replace_once(with_timing("    timing: {line_time_us: 70}"),
                            "    fovy_deg: 18\n    resolution_px: [640, 480]\n    timing",
                            "    fovy_deg: 18\n    resolution_px: [320, 240]\n    timing");
  const Scenario s = load(dir, "half", yaml);
  EXPECT_EQ(s.timing[1].line_time_us, 70.0);
  EXPECT_EQ(s.cameras[1].height_px, 240);
}

// The fuzzer's seed of these keys (fuzz/seeds/scenario_timing.yaml, scripts/fuzz.sh) is a valid
// scenario, so the fuzzing starts from inputs that reach every key.
TEST(SensorTimingKeys, TheFuzzSeedLoads) {
  const Scenario s =
      load_scenario(std::string(SM7_SOURCE_DIR) + "/fuzz/seeds/scenario_timing.yaml");
  ASSERT_EQ(s.timing.size(), 2u);
  EXPECT_EQ(s.timing[0].exposure_ms, 8.0);
  EXPECT_EQ(s.timing[1].line_time_us, 30.0);
  EXPECT_EQ(s.timing[1].band_rows, 16);
  // ... and the keys beside them: the stated timing, the loop while moving.
  ASSERT_TRUE(s.known.at(0).timing && s.known.at(1).timing);
  EXPECT_EQ(s.known[0].timing->latency_ms, 18.0);
  EXPECT_TRUE(s.motion.continuous() && s.motion.compensate);
  EXPECT_EQ(s.motion.tool_speed_mm_s, 150.0);
}

}  // namespace
}  // namespace sm7::app
