// The loop that looks while moving (controller/vision_control_loop.hpp, ContinuousMotion) with a
// robot and a rig that say exactly when and what: the loop has the robot follow the whole path,
// pairs each camera's pixel with the encoders read with its frame, or, compensating, with the
// reported stream at the sample's mid-exposure time from the stamp and the stated timing, and
// hands the method both times.
#include <gtest/gtest.h>

#include <vector>

#include "controller/estimation_method.hpp"
#include "controller/vision_control_loop.hpp"

namespace sm7::controller {
namespace {

// Encoders that tell the moment they were read: θ1 = 0.5 + t rad/s, the rest fixed.
JointSet encoders_at(double t_s) {
  return {0.5 + t_s, -1.0, 50.0, 0.25};
}

class PathRobot : public Robot {
 public:
  JointSet move_to(const JointSet& command) override {
    ++moves;
    return command;
  }
  void follow(const std::vector<JointSet>& path, double step_time_s) override {
    followed_steps = static_cast<int>(path.size());
    followed_step_s = step_time_s;
  }
  std::optional<JointSet> reported_encoders_at(double t_s) const override {
    return followed_steps ? std::optional(encoders_at(t_s)) : std::nullopt;
  }
  int moves = 0;
  int followed_steps = 0;
  double followed_step_s = 0.0;
};

// Camera q sees the tool at pixel (10 q, 100 + 10 q); its frame of step k is stamped at
// 0.5 k + 0.03 + 0.001 q s and paired with encoders read 5 ms before (read then, as the robot's).
class TimedRig : public CameraRig {
 public:
  int camera_count() const override { return 3; }
  std::string camera_name(int camera) const override { return "cam" + std::to_string(camera); }
  std::vector<Observation> look(const Look& look) override {
    times_.clear();
    std::vector<Observation> obs;
    for (int q = 0; q < 3; ++q) {
      obs.push_back(Eigen::Vector2d(10.0 * q, 100.0 + 10.0 * q));
      if (look.kind != LookKind::kTrajectory || !moving) continue;
      const double stamp = 0.5 * look.index + 0.03 + 0.001 * q;
      times_.push_back({stamp, stamp - 0.005, encoders_at(stamp - 0.005)});
    }
    return obs;
  }
  std::vector<FrameTime> frame_times() const override { return times_; }
  bool moving = true;

 private:
  std::vector<FrameTime> times_;
};

// Keeps the trajectory's samples of its last call; estimates nothing (the loop then places nothing).
class Recorder : public EstimationMethod {
 public:
  MethodEstimate estimate(const MethodInput& input, const EstimationContext&) override {
    samples = input.samples;
    return {};
  }
  std::vector<std::vector<MethodSample>> samples;
};

const std::vector<JointSet> kPath = {
    {0.5, -1.0, 50.0, 0.25}, {0.6, -1.1, 55.0, 0.25}, {0.7, -1.2, 60.0, 0.25}};

LoopResult run_loop(PathRobot& robot, TimedRig& rig, Recorder& method,
                    std::optional<ContinuousMotion> motion) {
  LoopOptions options;
  options.method = &method;
  options.continuous = motion;
  VisionControlLoop loop(robot, rig, options);
  return loop.run(kPath, std::vector<Observation>(3, Eigen::Vector2d(1.0, 2.0)));
}

TEST(LoopWhileMoving, PairsEachPixelWithTheEncodersReadWithItsFrame) {
  PathRobot robot;
  TimedRig rig;
  Recorder method;
  const LoopResult r = run_loop(robot, rig, method, ContinuousMotion{0.5, false, {}});
  // One follow of the whole path, no move of a step (the placement is not made: no estimate).
  EXPECT_EQ(robot.followed_steps, 3);
  EXPECT_EQ(robot.followed_step_s, 0.5);
  EXPECT_EQ(robot.moves, 0);
  ASSERT_EQ(r.steps.size(), 3u);
  for (const StepRecord& step : r.steps) {
    // The step's encoders: the reported stream's as the setpoint passes it (k · 0.5 s).
    EXPECT_EQ(step.encoders.theta1_rad, encoders_at(0.5 * step.look.index).theta1_rad);
  }
  ASSERT_EQ(method.samples.size(), 3u);
  for (int q = 0; q < 3; ++q) {
    ASSERT_EQ(method.samples[q].size(), 3u);
    for (int k = 0; k < 3; ++k) {
      const MethodSample& s = method.samples[q][k];
      const double stamp = 0.5 * k + 0.03 + 0.001 * q;
      ASSERT_TRUE(s.frame_time_s && s.encoders_time_s);
      EXPECT_EQ(*s.frame_time_s, stamp);
      EXPECT_EQ(*s.encoders_time_s, stamp - 0.005);
      EXPECT_EQ(s.F_mm, forward_kinematics(encoders_at(stamp - 0.005)));  // (1)
    }
  }
}

TEST(LoopWhileMoving, CompensatingTakesTheStreamAtMidExposure) {
  PathRobot robot;
  TimedRig rig;
  Recorder method;
  // Camera 1 states exposure 8 ms, 20 us a row, 20 ms latency; the others state nothing (0).
  ContinuousMotion motion{0.5, true, {{}, {8.0, 20.0, 20.0}, {}}};
  run_loop(robot, rig, method, motion);
  ASSERT_EQ(method.samples.size(), 3u);
  for (int q = 0; q < 3; ++q) {
    for (int k = 0; k < 3; ++k) {
      const MethodSample& s = method.samples[q].at(k);
      const double stamp = 0.5 * k + 0.03 + 0.001 * q;
      // stamp − latency + row · line time + exposure / 2, the row the pixel's y (100 + 10 q).
      const double mid = q == 1 ? stamp - 0.020 + 110.0 * 20e-6 + 0.004 : stamp;
      ASSERT_TRUE(s.frame_time_s && s.encoders_time_s);
      EXPECT_EQ(*s.frame_time_s, stamp);
      EXPECT_NEAR(*s.encoders_time_s, mid, 1e-15);
      EXPECT_EQ(s.F_mm, forward_kinematics(encoders_at(*s.encoders_time_s)));  // (1)
    }
  }
}

TEST(LoopWhileMoving, ASettledLoopsSamplesHaveNoTimes) {
  PathRobot robot;
  TimedRig rig;
  rig.moving = false;
  Recorder method;
  run_loop(robot, rig, method, std::nullopt);
  EXPECT_EQ(robot.followed_steps, 0);
  EXPECT_EQ(robot.moves, 3);
  for (const auto& camera : method.samples) {
    ASSERT_EQ(camera.size(), 3u);
    for (const MethodSample& s : camera) EXPECT_FALSE(s.frame_time_s || s.encoders_time_s);
  }
}

}  // namespace
}  // namespace sm7::controller
