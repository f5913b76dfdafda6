// One whole step of the vision control loop for three cameras, as app::SimRig and the loop do it:
// the robot moves one trajectory step and settles through physics, every camera renders, the sensor
// model adds noise, the detector searches the predicted region of interest, then every camera's fit
// (4)-(5) and the joint estimate (6)-(7) are redone. The counters split the step into its parts
// (ms per step); BM_LoopStep_ThreeRendersAlone is the reference for the loop step's cost as a
// multiple of its renders (docs/performance.md). BM_LoopStep_ThreeCamerasKeptFrames is the step of a
// later trial: its frames found among the kept ones and only the pixels its ROI search reads exposed,
// as the loop does with a prediction.
#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <memory>

#include "app/rig/sim_rig.hpp"
#include "app/rig/sim_setup.hpp"
#include "app/rig/trial.hpp"
#include "bench/micro/bench_fixture.hpp"
#include "controller/joint_estimator.hpp"
#include "sim/camera_geometry.hpp"
#include "vision/parameter_estimator.hpp"
#include "vision/sensor_model.hpp"
#include "vision/tag_detector.hpp"

namespace sm7::bench {
namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

// How the step's frames are made: drawn and exposed whole (--full-frames), or found among the frames
// kept by earlier trials (sim/frame_memo.hpp) with only the pixels the ROI search reads exposed
// (app::SimRig::expose).
enum class Frames { kWhole, kKept };

void loop_step(benchmark::State& state, Frames frames) {
  BenchCell& b = default_cell();
  sim::World& world = b.cell->world();
  const int cameras = world.camera_count();
  // The kept frames: a renderer of its own that keeps them; the steps go back and forth between
  // two states, so after the first two every frame is found, as in a later noise trial.
  std::unique_ptr<sim::Renderer> keeping;
  if (frames == Frames::kKept) {
    keeping = std::make_unique<sim::Renderer>(world);
    keeping->keep_frames(app::kCellFrameMemoBytes);
  }
  const auto& traj = b.scenario.trajectory;
  const vision::SensorModel sensor(b.scenario.sensor);
  vision::TagDetector detector;
  // Samples so far (the steps before kMidStep, exact projections) per camera, and the target
  // pixels.
  std::vector<std::vector<vision::Sample>> samples(cameras);
  std::vector<controller::Observation> target;
  for (int c = 0; c < cameras; ++c) {
    const sim::CameraGeometry g = sim::camera_geometry(world, c);
    for (int k = 0; k < kMidStep; ++k) {
      const Eigen::Vector3d F = controller::forward_kinematics(traj[k]);
      samples[c].push_back({F, *g.project(F), 1.0});
    }
    target.push_back(g.project(b.scenario.target_mm));
  }
  double physics = 0, render = 0, noise = 0, detect = 0, estimate = 0;
  int step = kMidStep, found = 0;
  std::uint64_t seed = 1;
  for (auto _ : state) {
    step = step == kMidStep ? kMidStep + 1 : kMidStep;  // one trajectory step, back and forth
    auto t = Clock::now();
    const sim::MoveResult move = b.robot->move_to(app::to_sim(traj[step]));
    world.forward();
    physics += ms_since(t);
    const Eigen::Vector3d F = controller::forward_kinematics(app::from_sim(move.encoders));
    std::vector<std::optional<vision::CameraParams>> models;
    for (int c = 0; c < cameras; ++c) {
      // The ROI as the loop predicts it: the motion of one step, around the tag's last position.
      const sim::CameraGeometry g = sim::camera_geometry(world, c);
      const Eigen::Vector2d p = *g.project(controller::forward_kinematics(traj[step]));
      const Eigen::Vector2d v =
          p - *g.project(controller::forward_kinematics(traj[2 * kMidStep + 1 - step]));
      const int half = app::kRoiHalfPx + static_cast<int>(std::ceil(2.0 * v.norm()));
      const vision::Roi roi{static_cast<int>(std::floor(p.x() + 0.3 * v.x())) - half,
                            static_cast<int>(std::floor(p.y() + 0.3 * v.y())) - half, 2 * half + 1,
                            2 * half + 1};
      const int width = g.width_px, height = g.height_px;
      const sm7::PixelRect region =
          sensor.region_for(vision::search_window(roi, width, height), width, height);
      t = Clock::now();
      sm7::GrayImage image = keeping ? keeping->render(c) : b.cell->renderer().render(c);
      render += ms_since(t);
      t = Clock::now();
      if (keeping) {
        sensor.apply_in_place(image, seed++, region);
      } else {
        sensor.apply_in_place(image, seed++);
      }
      noise += ms_since(t);
      t = Clock::now();
      const auto d = detector.detect(image, roi);
      detect += ms_since(t);
      t = Clock::now();
      std::vector<vision::Sample> s = samples[c];
      if (!d.empty()) ++found, s.push_back({F, d.front().centre, 1.0});
      models.push_back(vision::fit_camera(s).C);
      estimate += ms_since(t);
    }
    t = Clock::now();
    benchmark::DoNotOptimize(controller::estimate_joints(models, target, traj[step]).joints);
    estimate += ms_since(t);
  }
  b.robot->move_to(app::to_sim(traj[kMidStep]));
  world.forward();
  const double n = static_cast<double>(state.iterations());
  state.counters["physics_ms"] = physics / n;
  state.counters["render_ms"] = render / n;
  state.counters["sensor_ms"] = noise / n;
  state.counters["detect_ms"] = detect / n;
  state.counters["estimate_ms"] = estimate / n;
  state.counters["step_over_renders"] = (physics + render + noise + detect + estimate) / render;
  state.counters["detected"] = found / (n * cameras);
}

void BM_LoopStep_ThreeCameras(benchmark::State& state) {
  loop_step(state, Frames::kWhole);
}
// The physics is still simulated here (in a later trial the cell's move memo finds it too).
void BM_LoopStep_ThreeCamerasKeptFrames(benchmark::State& state) {
  loop_step(state, Frames::kKept);
}

void BM_LoopStep_ThreeRendersAlone(benchmark::State& state) {
  BenchCell& b = default_cell();
  for (auto _ : state) {
    for (int c = 0; c < b.cell->world().camera_count(); ++c) {
      benchmark::DoNotOptimize(b.cell->renderer().render(c).pixels.data());
    }
  }
}

BENCHMARK(BM_LoopStep_ThreeCameras)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_LoopStep_ThreeCamerasKeptFrames)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_LoopStep_ThreeRendersAlone)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace sm7::bench

BENCHMARK_MAIN();
