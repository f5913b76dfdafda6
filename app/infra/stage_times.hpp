#pragma once
// Where a trial's wall time goes: a cheap accumulator that SimArm, SimRig and run_trial fill when
// given one (benchmarks only; timings are not deterministic, so they never reach result.json).
// controller/ and vision/ know nothing of it: the loop's own work (fits (4)-(5), estimation
// (6)-(7), kinematics) is the loop's wall time minus the robot's moves and the cameras'
// observations.
#include <chrono>

namespace sm7::app {

struct StageTimes {
  double physics_s = 0.0;  // SimArm::move_to: MuJoCo steps until settled
  double render_s = 0.0;   // Renderer::render
  double sensor_s = 0.0;   // SensorModel::apply_in_place
  double detect_s = 0.0;   // TagDetector::detect, ROI and full-frame searches
  double observe_s = 0.0;  // whole SimRig::look calls (the above plus ground truth, obstacles)
  double loop_s = 0.0;     // whole VisionControlLoop::run
  double trial_s = 0.0;    // whole run_trial (reset, loop, JSON)
  int frames = 0;          // looks (a region and then the whole image, where the region failed: one)
  int detections = 0;      // detector calls (ROI and full frame)
  int full_frame_detections = 0;

  // The loop's own computation: fits, joint estimation, kinematics.
  double estimation_s() const { return loop_s - physics_s - observe_s; }
  // Ground truth and scene bookkeeping inside observations (projections, ray casts, obstacles).
  double truth_s() const { return observe_s - render_s - sensor_s - detect_s; }

  StageTimes& operator+=(const StageTimes& o) {
    physics_s += o.physics_s, render_s += o.render_s, sensor_s += o.sensor_s,
        detect_s += o.detect_s;
    observe_s += o.observe_s, loop_s += o.loop_s, trial_s += o.trial_s, frames += o.frames;
    detections += o.detections, full_frame_detections += o.full_frame_detections;
    return *this;
  }
};

// Adds the wall time of its scope to *target (nothing when target is null).
class ScopedTimer {
 public:
  explicit ScopedTimer(double* target) : target_(target) {
    if (target_) start_ = std::chrono::steady_clock::now();
  }
  ~ScopedTimer() {
    if (target_)
      *target_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }
  ScopedTimer(const ScopedTimer&) = delete;
  ScopedTimer& operator=(const ScopedTimer&) = delete;

 private:
  double* target_;
  std::chrono::steady_clock::time_point start_;
};

// The field of a possibly null accumulator, or null.
inline double* field(StageTimes* t, double StageTimes::*f) {
  return t ? &(t->*f) : nullptr;
}

}  // namespace sm7::app
