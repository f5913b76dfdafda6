// A loop that looks while moving, from a scenario file through `sm7sim run` (docs/scenarios.md, "A
// loop that looks while moving" and "Sensor timing"): the keys reach the loop, the files say when
// each look's truth is and how far the tag smeared, and the numbers do not depend on --jobs.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <nlohmann/json.hpp>

#include "support_bad_input.hpp"
#include "support_cli.hpp"

namespace sm7::app {
namespace {

using namespace testing;  // run_cli, ScratchDir, read_text, kSmallScenario
namespace fs = std::filesystem;
using Json = nlohmann::json;

constexpr double kPeriodS = 1.0 / 30.0;  // the cameras' frame rate, below

// The small scenario with both cameras timed alike (exposure_ms, a global shutter, 30 Hz, stamped
// 4 ms after the trigger), the user stating that timing, and the loop moving at 400 mm/s.
std::string moving(double exposure_ms, bool compensate) {
  const std::string e = std::to_string(exposure_ms);
  const std::string timing = "    timing: {exposure_ms: " + e +
                             ", latency_ms: 4, frame_rate_hz: 30}\n"
                             "    known: {timing: {exposure_ms: " +
                             e + ", line_time_us: 0, latency_ms: 4}}\n";
  std::string yaml = replace_once(kSmallScenario, "    resolution_px: [640, 480]\n  - name: side",
                                  "    resolution_px: [640, 480]\n" + timing + "  - name: side");
  yaml = replace_once(yaml, "    resolution_px: [640, 480]\ntarget",
                      "    resolution_px: [640, 480]\n" + timing + "target");
  return yaml + "motion: {mode: continuous, tool_speed_mm_s: 400, compensate: " +
         (compensate ? "true" : "false") + "}\n";
}

Json run(const ScratchDir& dir, const std::string& name, const std::string& yaml,
         const std::string& options = "") {
  const fs::path scene = dir.write(name + ".yaml", yaml);
  const fs::path out = dir / name;
  const CliResult r = run_cli("run '" + scene.string() + "' --figures none " + options + " -o '" +
                              out.string() + "'");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return Json::parse(read_text(out / "result.json"));
}

TEST(MotionCli, TheFilesSayWhenEachLookWasAndHowFarTheTagSmeared) {
  const ScratchDir dir("motion-cli");
  const Json short_exposure = run(dir, "e2", moving(2.0, false));
  const Json long_exposure = run(dir, "e8", moving(8.0, false));
  // The pace stated as a speed: the mean speed the result states is that speed, its step time the
  // path's length over (steps - 1) such steps.
  const Json& m = long_exposure.at("motion");
  EXPECT_EQ(m.at("mode"), "continuous");
  EXPECT_NEAR(m.at("tool_speed_mean_mm_s").get<double>(), 400.0, 1e-9);
  EXPECT_NEAR(m.at("step_time_ms").get<double>(), m.at("tool_path_mm").get<double>() / 4 / 0.4,
              1e-9);
  const double step_s = m.at("step_time_ms").get<double>() / 1000.0;

  const Json& a = short_exposure.at("trials")[0].at("timed_truth_by_step");
  const Json& b = long_exposure.at("trials")[0].at("timed_truth_by_step");
  ASSERT_EQ(a.size(), 5u);
  ASSERT_EQ(b.size(), 5u);
  int compared = 0;
  for (std::size_t k = 0; k < b.size(); ++k) {
    for (std::size_t c = 0; c < 2; ++c) {
      SCOPED_TRACE("step " + std::to_string(k) + " camera " + std::to_string(c));
      // A global shutter's truth is the middle of the exposure of the camera's first frame
      // triggered at or after the setpoint passed the step: a whole number of 30 Hz periods (to
      // the rounding of the clock's sums, 1e-9 s), at most a period after k · T.
      const double t = b[k].at(c).at("truth_time_s").get<double>();
      const double trigger = t - 0.004;  // half of 8 ms
      const double periods = trigger / kPeriodS;
      EXPECT_NEAR(periods, std::round(periods), 1e-6);
      EXPECT_GE(trigger, step_s * static_cast<double>(k) - 1e-9);
      EXPECT_LT(trigger, step_s * static_cast<double>(k) + kPeriodS + 1e-9);
      EXPECT_NEAR(a[k].at(c).at("truth_time_s").get<double>(), trigger + 0.001, 1e-12);
      // Over a few milliseconds the tag's image moves at a nearly steady speed, so the streak
      // is nearly proportional to the exposure: 8 ms smears it 4 times as far as 2 ms (±10 %,
      // the change of speed over the 3 ms between the two exposures' middles; where the arm is
      // nearly still, below 1 px, the ratio says nothing and is not compared).
      const double blur2 = a[k].at(c).at("blur_px").get<double>();
      const double blur8 = b[k].at(c).at("blur_px").get<double>();
      EXPECT_GE(blur2, 0.0);
      if (blur8 < 1.0) continue;
      EXPECT_NEAR(blur8 / blur2, 4.0, 0.4);
      ++compared;
    }
  }
  EXPECT_GT(compared, 0) << "the arm never moved a pixel in 8 ms: the test compares nothing";
}

TEST(MotionCli, CompensatedTrialsAreTheSameNumbersWhateverTheJobs) {
  const ScratchDir dir("motion-jobs");
  const std::string yaml = moving(8.0, true);
  const Json one = run(dir, "j1", yaml, "--trials 2 --jobs 1");
  const Json two = run(dir, "j2", yaml, "--trials 2 --jobs 2");
  ASSERT_EQ(one.at("trials").size(), 2u);
  EXPECT_EQ(one.at("trials"), two.at("trials"));
  EXPECT_EQ(read_text(dir / "j1" / "steps.csv"), read_text(dir / "j2" / "steps.csv"));
  EXPECT_NE(read_text(dir / "j1" / "steps.csv").find(",truth_time_s,blur_px\n"), std::string::npos);
}

}  // namespace
}  // namespace sm7::app
