// A dataset spec's sensor timing keys and `motion`: they load as written (a spec without them is not
// timed), and every bad value (negative, non-finite, out of range, a reversed range, an exposure or a
// rolling-shutter readout longer than the frame period, a rolling shutter in a distorted camera) gets
// one message naming the key, exit status 2, and nothing written. Nothing here renders: each case
// fails before the first sample is made.
#include <gtest/gtest.h>

#include <filesystem>
#include <ostream>

#include "app/scenario/dataset_spec.hpp"
#include "support_bad_input.hpp"
#include "support_cli.hpp"

namespace sm7::app {
namespace {

using testing::run_cli;
using testing::ScratchDir;
namespace fs = std::filesystem;

// The paper's cameras: 640 x 480, 30 Hz unless frame_rate_hz says otherwise (a 33.3 ms period).
std::string spec(const std::string& extra, const std::string& scene = "scenes/paper/no_obstacle") {
  return std::string("name: t\nseed: 3\nsamples: 4\nscene: ") + SM7_SOURCE_DIR + "/" + scene +
         ".yaml\n"
         "poses: {mode: joint_limits, theta1_deg: [-20, 60], theta2_deg: [-120, 0], d3_mm: [0, "
         "150]}\n" +
         extra;
}

TEST(DatasetTimingSpec, KeysLoadAsWritten) {
  const ScratchDir dir("timing-spec");
  const DatasetSpec still = load_dataset_spec(dir.write("still.yaml", spec("")).string());
  EXPECT_FALSE(still.timed());
  EXPECT_FALSE(still.timing.any());
  const DatasetSpec s = load_dataset_spec(
      dir.write("timed.yaml",
                spec("sensor: {exposure_ms: [2, 8], line_time_us: 25, latency_ms: [5, 50], "
                     "frame_rate_hz: 25, subframes: 5, band_rows: 4}\n"
                     "motion: {theta1_deg_per_s: [-30, 30], d3_mm_per_s: 40}\n"))
          .string());
  EXPECT_TRUE(s.timed());
  ASSERT_TRUE(s.timing.exposure_ms && s.timing.line_time_us && s.timing.latency_ms);
  EXPECT_EQ(s.timing.exposure_ms->lo, 2.0);
  EXPECT_EQ(s.timing.exposure_ms->hi, 8.0);
  EXPECT_EQ(s.timing.line_time_us->lo, 25.0);
  EXPECT_EQ(s.timing.line_time_us->hi, 25.0);
  EXPECT_EQ(s.timing.latency_ms->hi, 50.0);
  EXPECT_EQ(*s.timing.frame_rate_hz, 25.0);
  EXPECT_EQ(*s.timing.subframes, 5);
  EXPECT_EQ(*s.timing.band_rows, 4);
  EXPECT_TRUE(s.motion.enabled);
  EXPECT_EQ(s.motion.theta1_deg_per_s.lo, -30.0);
  EXPECT_EQ(s.motion.d3_mm_per_s.hi, 40.0);
  EXPECT_EQ(s.motion.theta2_deg_per_s.hi, 0.0);  // absent: still
  // A motion alone makes a timed spec (its labels state times), an empty one too.
  EXPECT_TRUE(load_dataset_spec(dir.write("m.yaml", spec("motion: {}\n")).string()).timed());
}

struct Case {
  const char* what;
  std::string yaml;
  const char* fragment;  // must appear in the message
};
void PrintTo(const Case& c, std::ostream* os) {
  *os << c.what;
}

class DatasetTimingSpecErrors : public ::testing::TestWithParam<Case> {};

TEST_P(DatasetTimingSpecErrors, RejectedWithAClearMessage) {
  const Case& c = GetParam();
  const ScratchDir dir("timing-err");
  const fs::path file = dir.write("bad.yaml", c.yaml);
  const fs::path out = dir / "out";
  const auto r = run_cli("dataset '" + file.string() + "' -o '" + out.string() + "'");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find(c.fragment), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("bad.yaml"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out)) << "nothing may be written";
}

INSTANTIATE_TEST_SUITE_P(
    All, DatasetTimingSpecErrors,
    ::testing::Values(
        Case{"negative exposure", spec("sensor: {exposure_ms: -1}\n"),
             "sensor.exposure_ms: expected a number in [0, 10000] ms"},
        Case{"non-finite exposure", spec("sensor: {exposure_ms: [1, .inf]}\n"),
             "sensor.exposure_ms[1]: expected a finite number"},
        Case{"NaN latency", spec("sensor: {latency_ms: .nan}\n"),
             "sensor.latency_ms: expected a finite number"},
        Case{"negative line time", spec("sensor: {line_time_us: [-5, 10]}\n"),
             "sensor.line_time_us[0]: expected a number in [0, 1e+06] us"},
        Case{"reversed latency range", spec("sensor: {latency_ms: [30, 10]}\n"),
             "sensor.latency_ms: expected [lo, hi] with lo <= hi"},
        Case{"exposure longer than the period", spec("sensor: {exposure_ms: [10, 40]}\n"),
             "sensor.exposure_ms: expected an exposure no longer than the frame period of camera"},
        Case{"exposure longer than a faster camera's period",
             spec("sensor: {exposure_ms: 20, frame_rate_hz: 60}\n"),
             "sensor.exposure_ms: expected an exposure no longer than the frame period of camera"},
        // 479 rows x 70 us = 33.5 ms > 33.3 ms.
        Case{"readout longer than the period", spec("sensor: {line_time_us: 70}\n"),
             "sensor.line_time_us: expected a line time whose readout fits the frame period of camera"},
        // 479 rows x 50 us + 10 ms = 34 ms.
        Case{"readout and exposure longer than the period",
             spec("sensor: {line_time_us: [0, 50], exposure_ms: 10}\n"),
             "sensor.line_time_us: expected a line time whose readout fits the frame period of camera"},
        Case{"zero frame rate", spec("sensor: {frame_rate_hz: 0}\n"),
             "sensor.frame_rate_hz: expected a number in (0, 10000] Hz"},
        Case{"zero sub-frames", spec("sensor: {exposure_ms: 5, subframes: 0}\n"),
             "sensor.subframes: expected a whole number in [1, 256]"},
        Case{"zero band rows", spec("sensor: {line_time_us: 5, band_rows: 0}\n"),
             "sensor.band_rows: expected a whole number in [1,"},
        Case{"rolling shutter in a distorted camera",
             spec("sensor: {line_time_us: [0, 10]}\n", "scenes/examples/lens"),
             "sensor.line_time_us: expected 0 (a global shutter): camera"},
        Case{"unknown motion key", spec("motion: {theta1_deg_s: 5}\n"),
             "motion.theta1_deg_s: expected one of the known keys"},
        Case{"motion too fast", spec("motion: {d3_mm_per_s: [0, 9000]}\n"),
             "motion.d3_mm_per_s[1]: expected a number in [-5000, 5000] mm per second"},
        Case{"non-finite motion", spec("motion: {theta4_deg_per_s: .inf}\n"),
             "motion.theta4_deg_per_s: expected a finite number"},
        Case{"reversed motion range", spec("motion: {theta2_deg_per_s: [50, -50]}\n"),
             "motion.theta2_deg_per_s: expected [lo, hi] with lo <= hi"}),
    [](const ::testing::TestParamInfo<Case>& param) {
      return testing::param_name(param.param.what);
    });

}  // namespace
}  // namespace sm7::app
