// app/rig/trial_wire: a trial result crosses from a worker process to the parent as one line, and
// must arrive exactly as it left (the property that makes `--jobs` unable to change a number).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "app/rig/trial_wire.hpp"

namespace sm7::app {
namespace {

// Values whose decimal text is long or awkward: the line must carry every bit.
TrialResult awkward_result() {
  TrialResult r;
  r.trial = 7;
  r.seed = 0xFFFFFFFFFFFFFFFFULL;  // above 2^63: must survive as unsigned
  r.status = controller::LoopStatus::kPlaced;
  r.message = "a \"quoted\" message\nwith a newline";
  r.target_mm = {512.949, -243.686, 132.3};
  r.placement = Placement{0.1 + 0.2,
                          std::nextafter(1.0, 2.0),
                          {0.1, -2.0 / 3.0, 40.0, M_PI},
                          {1.0 / 3.0, 1e-300, -5e-324},
                          {0.0, -0.0, 199.99999999999997, 1.5}};
  r.final_estimate = TargetEstimate{controller::JointEstimateStatus::kMaxIterations, 0.123456789};
  r.unsettled_moves = 2;
  r.simulated_time_s = 12.345678901234567;
  r.method = "refine:rounds=2,weight=0.10000000000000001";
  r.extra_moves = 2;
  r.extra_frames = 5;
  r.method_wall_s = 0.1 + 0.2;
  TrialCamera a;
  a.name = "cam_left";
  a.fit_status = vision::FitStatus::kConverged;
  a.C = vision::CameraParams();
  *a.C << 0.32905790172364324, -0.46752257605232767, -0.4622183943234606, 0.3217388065090523,
      346.01873869165337, 261.337720785422;
  a.fit_rms_px = 0.21389897433000843;
  a.fit_iterations = 6;
  a.samples_used = 18;
  a.missing_steps = {9, 10, 11};
  a.target_px = Eigen::Vector2d(319.5, 239.49999999999997);
  TrialCamera b;  // a camera whose fit failed: nothing optional is set
  b.name = "cam_right";
  b.fit_status = vision::FitStatus::kDegenerateSamples;
  r.cameras = {a, b};
  TrialStep s;
  s.step = 3;
  s.joints = {0.7, -1.6, 40.5, 0.96};
  s.F_mm = {480.0, -260.0, 165.0};
  s.target_estimate_mm = Eigen::Vector3d(512.0, -243.0, 132.0);
  s.cameras = {StepCamera{Eigen::Vector2d(1.0, 2.0), Eigen::Vector2d(1.5, 2.5), true,
                          // A look while moving: its timed truth (a moment, a blur) crosses too.
                          Eigen::Vector2d(1.25, 2.25), 0.1 + 0.7, 1.0 / 3.0},
               StepCamera{}};
  r.steps = {s, TrialStep{}};
  return r;
}

void expect_same_bits(double a, double b) {
  EXPECT_EQ(std::signbit(a), std::signbit(b));
  EXPECT_EQ(a, b);
}

TEST(TrialWire, RoundTripKeepsEveryBit) {
  const TrialResult r = awkward_result();
  const std::string line = to_wire(r);
  EXPECT_EQ(line.find('\n'), std::string::npos) << "one line";
  const TrialResult back = from_wire(line);
  EXPECT_EQ(back.trial, r.trial);
  EXPECT_EQ(back.seed, r.seed);
  EXPECT_EQ(back.status, r.status);
  EXPECT_EQ(back.message, r.message);
  EXPECT_EQ(back.target_mm, r.target_mm);
  ASSERT_TRUE(back.placement);
  expect_same_bits(back.placement->error_rms_mm, r.placement->error_rms_mm);
  expect_same_bits(back.placement->error_euclid_mm, r.placement->error_euclid_mm);
  EXPECT_EQ(back.placement->final_position_mm, r.placement->final_position_mm);
  expect_same_bits(back.placement->final_command.theta2_rad, -0.0);
  EXPECT_EQ(back.placement->final_joints.theta4_rad, M_PI);
  ASSERT_TRUE(back.final_estimate);
  EXPECT_EQ(back.final_estimate->status, r.final_estimate->status);
  EXPECT_EQ(back.final_estimate->residual_rms_px, r.final_estimate->residual_rms_px);
  EXPECT_EQ(back.simulated_time_s, r.simulated_time_s);
  EXPECT_EQ(back.method, r.method);
  EXPECT_EQ(back.extra_moves, r.extra_moves);
  EXPECT_EQ(back.extra_frames, r.extra_frames);
  EXPECT_EQ(back.method_wall_s, r.method_wall_s);
  ASSERT_EQ(back.cameras.size(), 2u);
  EXPECT_EQ(*back.cameras[0].C, *r.cameras[0].C);
  EXPECT_EQ(back.cameras[0].fit_rms_px, r.cameras[0].fit_rms_px);
  EXPECT_EQ(back.cameras[0].missing_steps, r.cameras[0].missing_steps);
  EXPECT_EQ(back.cameras[0].target_px, r.cameras[0].target_px);
  EXPECT_FALSE(back.cameras[0].target_truth_px);
  EXPECT_EQ(back.cameras[1].fit_status, vision::FitStatus::kDegenerateSamples);
  EXPECT_FALSE(back.cameras[1].C || back.cameras[1].fit_rms_px || back.cameras[1].target_px);
  ASSERT_EQ(back.steps.size(), 2u);
  EXPECT_EQ(back.steps[0].joints.d3_mm, 40.5);
  EXPECT_EQ(back.steps[0].cameras[0].model_px, r.steps[0].cameras[0].model_px);
  EXPECT_TRUE(back.steps[0].cameras[0].truth_visible);
  EXPECT_FALSE(back.steps[0].cameras[1].detected_px);
  EXPECT_FALSE(back.steps[1].target_estimate_mm);
  expect_same_bits(*back.steps[0].cameras[0].truth_time_s, 0.1 + 0.7);
  expect_same_bits(*back.steps[0].cameras[0].blur_px, 1.0 / 3.0);
  EXPECT_FALSE(back.steps[0].cameras[1].truth_time_s || back.steps[0].cameras[1].blur_px);
  // And the line of the copy is the line of the original.
  EXPECT_EQ(to_wire(back), line);
}

TEST(TrialWire, AResultThatDidNotPlaceHasNoPlacement) {
  TrialResult r;
  r.status = controller::LoopStatus::kTooFewCameras;
  const TrialResult back = from_wire(to_wire(r));
  EXPECT_EQ(back.status, controller::LoopStatus::kTooFewCameras);
  EXPECT_FALSE(back.placement);
  EXPECT_FALSE(back.final_estimate);
}

TEST(TrialWire, AStillLooksLineHasNoTimedTruth) {
  // A loop that settles writes the line it always wrote: no key of a look while moving.
  TrialResult r;
  TrialStep s;
  s.cameras = {StepCamera{}};
  r.steps = {s};
  const std::string line = to_wire(r);
  EXPECT_EQ(line.find("truth_time_s"), std::string::npos);
  EXPECT_EQ(line.find("blur_px"), std::string::npos);
}

TEST(TrialWire, AFailedMethodsTrialCrossesWithItsMessage) {
  // The message as a method may make it: quotes, a tab, a newline, non-ASCII.
  TrialResult r;
  r.method = "mylab:k=3";
  r.status = controller::LoopStatus::kMethodFailed;
  r.message = "method 'mylab:k=3' threw: \"bad\"\tfit\nat step 2 \xc2\xb1";
  const TrialResult back = from_wire(to_wire(r));
  EXPECT_EQ(back.status, controller::LoopStatus::kMethodFailed);
  EXPECT_STREQ(controller::to_string(back.status), "method_failed");
  EXPECT_EQ(back.message, r.message);
  EXPECT_EQ(back.method, r.method);
  EXPECT_EQ(to_wire(r).find('\n'), std::string::npos);  // one line
}

TEST(TrialWire, AMalformedLineIsAnError) {
  EXPECT_THROW(from_wire("{\"trial\": 1}"), std::runtime_error);
  EXPECT_THROW(from_wire("not json"), std::runtime_error);
}

}  // namespace
}  // namespace sm7::app
