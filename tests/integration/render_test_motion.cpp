// A loop that looks while moving (docs/scenarios.md, "A loop that looks while moving") in the
// simulated cell: the robot follows the trajectory without stopping, every camera takes its first
// frame at or after the setpoint passes a step, and the loop pairs each detection with the encoders
// read with its frame, or, compensating, with the reported encoders at its mid-exposure time.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "app/rig/trial.hpp"
#include "app/scenario/scenario.hpp"
#include "support_cli.hpp"

namespace sm7::app {
namespace {

// The paper's scene with `motion` and every camera timed as `timing`, which the user states exactly
// (cameras[i].known.timing: what compensation reads).
Scenario paper_scene(const MotionSpec& motion, const sim::SensorTiming& timing = {}) {
  Scenario s = load_scenario(testing::kPaperScene);
  s.motion = motion;
  s.timing.assign(s.cameras.size(), timing);
  s.known.resize(s.cameras.size());
  for (auto& k : s.known)
    k.timing = controller::StatedTiming{timing.exposure_ms, timing.line_time_us, timing.latency_ms};
  return s;
}

MotionSpec continuous(double step_time_ms, bool compensate = false) {
  return {MotionMode::kContinuous, step_time_ms, compensate};
}

TEST(Motion, SettleIsTheLoopOfBefore) {
  // motion absent or mode settle: the paper's numbers, bit for bit (sm7sim run
  // scenes/paper/no_obstacle.yaml --trials 2 gives these placement errors (9)).
  for (const MotionSpec& m : {MotionSpec{}, MotionSpec{MotionMode::kSettle, 0.0, false}}) {
    const Scenario s = paper_scene(m);  // a cell keeps its scenario's address
    Cell cell(s);
    const TrialResult t0 = run_trial(cell, 0), t1 = run_trial(cell, 1);
    ASSERT_TRUE(t0.placement && t1.placement);
    EXPECT_EQ(t0.placement->error_rms_mm, 0.5240051146278968);
    EXPECT_EQ(t1.placement->error_rms_mm, 0.5398062112668494);
    for (const TrialStep& step : t0.steps) {
      for (const StepCamera& c : step.cameras) EXPECT_FALSE(c.truth_time_s || c.blur_px);
    }
  }
}

TEST(Motion, SlowContinuousMotionPlacesWhereSettlingDoes) {
  // Exposure 0, latency 0: every sample's pixel and encoders are of one instant (the encoders to
  // their resolution), as a settled loop's are, only taken a little off the step (the servo's lag
  // at ~10 mm/s). The placement then differs from the settled loop's only as other frames' noise
  // moves it: the paper's scene places with a spread of ~0.01 mm between trials (the two above:
  // 0.524 and 0.540 mm), so 0.05 mm per coordinate is several times that, and far below what a
  // pairing error shows (the compensation test below: millimetres).
  const Scenario settle = paper_scene({}), slow = paper_scene(continuous(2000.0));
  Cell a(settle), b(slow);
  for (int trial = 0; trial < 2; ++trial) {
    const TrialResult s = run_trial(a, trial), c = run_trial(b, trial);
    ASSERT_TRUE(s.placement && c.placement) << c.message;
    std::printf("trial %d: settle %.4f mm, continuous at 2000 ms a step %.4f mm\n", trial,
                s.placement->error_rms_mm, c.placement->error_rms_mm);
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(c.placement->final_position_mm[i], s.placement->final_position_mm[i], 0.05)
          << "trial " << trial << " axis " << i;
    }
    // The ground truth's moment of step k is the camera's first trigger at or after k · 2 s: its
    // 30 Hz clock's next whole period (exposure 0, global: the trigger itself), inside the record.
    const double period_s = 1.0 / sim::kDefaultFrameRateHz;
    ASSERT_EQ(c.steps.size(), slow.trajectory.size());
    for (const TrialStep& step : c.steps) {
      const double t0_s = std::ceil(2.0 * step.step / period_s - 1e-9) * period_s;
      for (const StepCamera& cam : step.cameras) {
        ASSERT_TRUE(cam.truth_time_s && cam.blur_px);
        EXPECT_DOUBLE_EQ(*cam.truth_time_s, t0_s) << "step " << step.step;
        EXPECT_EQ(*cam.blur_px, 0.0);  // an exposure of 0 smears nothing
      }
    }
  }
}

TEST(Motion, CompensationBuysBackTheLatencyAtSpeed) {
  // 300 ms a step (the arm at up to ~0.1 m/s), frames stamped 40 ms after their trigger, exposure
  // 0 and a global shutter, the encoders sampled at the stamp. Pairing by frame, each sample's F
  // is where the tool was 40 ms after its pixel's instant: up to ~4 mm off along the path, varying
  // with the speed along it, which no camera model (3) absorbs: the fits' residual (8) grows well
  // above the detector's (~0.2 px here). Compensating, the loop takes the reported encoders at
  // stamp − latency, the pixel's own instant (to the stream's interpolation between 1 ms
  // readings), so its samples are as consistent as a settled loop's: every camera's fit residual
  // must be the smaller and the loop must place, with the smaller error when pairing by frame
  // places at all (here its residual (6)-(7) is above the bound: it does not).
  sim::SensorTiming late;
  late.latency_ms = 40.0;
  const Scenario by_frame = paper_scene(continuous(300.0), late);
  const Scenario by_time = paper_scene(continuous(300.0, true), late);
  // And the compensated samples do not depend on the latency at all: with exposure 0 their
  // encoders are the stream's at the trigger, whatever the stamp, and the frames are the same.
  sim::SensorTiming less_late;
  less_late.latency_ms = 10.0;
  const Scenario by_time_10 = paper_scene(continuous(300.0, true), less_late);
  Cell paired(by_frame), compensated(by_time), compensated_10(by_time_10);
  for (int trial = 0; trial < 2; ++trial) {
    const TrialResult p = run_trial(paired, trial), c = run_trial(compensated, trial);
    ASSERT_TRUE(c.placement) << c.message;
    std::printf("trial %d at 300 ms a step, latency 40 ms: paired %s, compensated %.4f mm\n", trial,
                p.placement ? (std::to_string(p.placement->error_rms_mm) + " mm").c_str()
                            : p.message.c_str(),
                c.placement->error_rms_mm);
    if (p.placement) {
      EXPECT_LT(c.placement->error_rms_mm, p.placement->error_rms_mm) << "trial " << trial;
    }
    ASSERT_EQ(p.cameras.size(), c.cameras.size());
    for (std::size_t q = 0; q < c.cameras.size(); ++q) {
      ASSERT_TRUE(p.cameras[q].fit_rms_px && c.cameras[q].fit_rms_px);
      std::printf("  %s fit residual (8): paired %.4f px, compensated %.4f px\n",
                  c.cameras[q].name.c_str(), *p.cameras[q].fit_rms_px, *c.cameras[q].fit_rms_px);
      EXPECT_LT(*c.cameras[q].fit_rms_px, *p.cameras[q].fit_rms_px) << c.cameras[q].name;
    }
    const TrialResult c10 = run_trial(compensated_10, trial);
    ASSERT_TRUE(c10.placement) << c10.message;
    EXPECT_EQ(c10.placement->final_position_mm, c.placement->final_position_mm);
  }
}

}  // namespace
}  // namespace sm7::app
