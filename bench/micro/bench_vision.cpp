// The per-image and per-step computations: the sensor model (as the default scene has it, and with a
// 1 px defocus blur), the tag detector on a full frame and in the region of interest the loop
// predicts from the previous steps, one camera's fit (4)-(5) from 21 samples, and the joint-angle
// estimate (6)-(7) for three cameras.
#include <benchmark/benchmark.h>

#include <cmath>

#include "app/rig/sim_rig.hpp"
#include "app/rig/sim_setup.hpp"
#include "bench/micro/bench_fixture.hpp"
#include "controller/joint_estimator.hpp"
#include "sim/camera_geometry.hpp"
#include "sim/tag_geometry.hpp"
#include "vision/parameter_estimator.hpp"
#include "vision/sensor_model.hpp"
#include "vision/tag_detector.hpp"

namespace sm7::bench {
namespace {

constexpr int kCamera = 1;

sm7::GrayImage noisy_frame() {
  BenchCell& b = default_cell();
  sm7::GrayImage image = b.cell->renderer().render(kCamera);
  vision::SensorModel(b.scenario.sensor).apply_in_place(image, 12345);
  return image;
}

// The loop's ROI (app/sim_rig.cpp): around the constant-velocity prediction from the tag's last two
// positions, kRoiHalfPx each side plus twice the last motion. Positions: ground truth of steps
// kMidStep - 2 and kMidStep - 1, the detections the loop would have had.
vision::Roi predicted_roi() {
  BenchCell& b = default_cell();
  const sim::CameraGeometry g = sim::camera_geometry(b.cell->world(), kCamera);
  const auto& traj = b.scenario.trajectory;
  const auto px = [&](int step) {
    return *g.project(controller::forward_kinematics(traj.at(step)));
  };
  const Eigen::Vector2d p1 = px(kMidStep - 2), p2 = px(kMidStep - 1);
  const Eigen::Vector2d v = p2 - p1, c = p2 + v;
  const int half = app::kRoiHalfPx + static_cast<int>(std::ceil(2.0 * v.norm()));
  return {static_cast<int>(std::floor(c.x())) - half, static_cast<int>(std::floor(c.y())) - half,
          2 * half + 1, 2 * half + 1};
}

// The sensor model with `params` applied to one of the default scene's ideal images, a new seed a
// frame.
void time_sensor(benchmark::State& state, const vision::SensorModelParams& params) {
  BenchCell& b = default_cell();
  const sm7::GrayImage ideal = b.cell->renderer().render(kCamera);
  const vision::SensorModel sensor(params);
  sm7::GrayImage image = ideal;
  std::uint64_t seed = 1;
  for (auto _ : state) {
    image.pixels = ideal.pixels;
    sensor.apply_in_place(image, seed++);
    benchmark::DoNotOptimize(image.pixels.data());
  }
}

void BM_SensorModel(benchmark::State& state) {
  time_sensor(state, default_cell().scenario.sensor);
}

// The same with a defocus blur of 1 px (the default scene has none): the blur's own cost.
void BM_SensorModel_Blur1px(benchmark::State& state) {
  vision::SensorModelParams params = default_cell().scenario.sensor;
  params.defocus_blur_sigma_px = 1.0;
  time_sensor(state, params);
}

void BM_Detect_FullFrame(benchmark::State& state) {
  const sm7::GrayImage image = noisy_frame();
  vision::TagDetector detector;
  for (auto _ : state) {
    const auto d = detector.detect(image);
    if (d.empty()) state.SkipWithError("no tag found");
    benchmark::DoNotOptimize(d.data());
  }
}

void BM_Detect_PredictedRoi(benchmark::State& state) {
  const sm7::GrayImage image = noisy_frame();
  const vision::Roi roi = predicted_roi();
  vision::TagDetector detector;
  for (auto _ : state) {
    const auto d = detector.detect(image, roi);
    if (d.empty()) state.SkipWithError("no tag found in the ROI");
    benchmark::DoNotOptimize(d.data());
  }
  state.counters["roi_px"] = roi.width;
}

// Per camera: the 21 steps' F (equation (1) of the trajectory) and their exact projections.
std::vector<std::vector<vision::Sample>> samples_per_camera() {
  BenchCell& b = default_cell();
  std::vector<std::vector<vision::Sample>> out(b.cell->world().camera_count());
  for (int c = 0; c < static_cast<int>(out.size()); ++c) {
    const sim::CameraGeometry g = sim::camera_geometry(b.cell->world(), c);
    for (const auto& q : b.scenario.trajectory) {
      const Eigen::Vector3d F = controller::forward_kinematics(q);
      out[c].push_back({F, *g.project(F), 1.0});
    }
  }
  return out;
}

void BM_FitCamera_21Samples(benchmark::State& state) {
  const auto samples = samples_per_camera().at(kCamera);
  for (auto _ : state) {
    const vision::FitResult r = vision::fit_camera(samples);
    if (!r.ok()) state.SkipWithError("fit did not converge");
    benchmark::DoNotOptimize(r.C.data());
  }
  state.counters["samples"] = static_cast<double>(samples.size());
}

void BM_EstimateJoints_3Cameras(benchmark::State& state) {
  BenchCell& b = default_cell();
  const auto samples = samples_per_camera();
  std::vector<std::optional<vision::CameraParams>> models;
  std::vector<controller::Observation> target;
  for (int c = 0; c < static_cast<int>(samples.size()); ++c) {
    models.push_back(vision::fit_camera(samples[c]).C);
    target.push_back(sim::camera_geometry(b.cell->world(), c).project(b.scenario.target_mm));
  }
  for (auto _ : state) {
    const auto r = controller::estimate_joints(models, target, b.scenario.trajectory.back());
    if (!r.ok()) state.SkipWithError("estimate did not converge");
    benchmark::DoNotOptimize(r.joints);
  }
}

BENCHMARK(BM_SensorModel)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SensorModel_Blur1px)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Detect_FullFrame)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Detect_PredictedRoi)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FitCamera_21Samples)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_EstimateJoints_3Cameras)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace sm7::bench
