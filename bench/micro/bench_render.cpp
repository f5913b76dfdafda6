// One 640 x 480 camera frame of the default scene (cam_centre, robot at the middle of the
// trajectory), rendered to an 8-bit grey image: the project's path (straight into the OSMesa
// buffer) beside MuJoCo's standard off-screen path (mjFB_OFFSCREEN + mjr_readPixels), each on the
// project's scene (no MSAA, no shadow map) and on the scene with MuJoCo's default <quality> (4x
// MSAA, 4096² shadow map). The renderer draws no shadows in either (mjRND_SHADOW off,
// sim/renderer.cpp), so the shadow map is allocated but not drawn. The GL back end is the process's
// (sim/gl_backend.hpp): `MUJOCO_GL=egl build/sm7bench --benchmark_filter=BM_Render` measures EGL,
// where the project's path draws into MuJoCo's off-screen buffer and reads it back.
//
// BM_RenderTimed_*: the same camera's frame over time (sim/timed_render.hpp), a still frame against
// a frame that sees motion: an exposure of 8 ms in the default sub-frames, a rolling shutter of 30 us
// a row in the default bands, and both. The scene is held still (state_at runs mj_forward on the
// settled state), so a frame costs its renders and forwards: what the timing itself costs.
#include <benchmark/benchmark.h>

#include "bench/micro/bench_fixture.hpp"
#include "sim/timed_render.hpp"

namespace sm7::bench {
namespace {

constexpr int kCamera = 1;  // cam_centre

void render(benchmark::State& state, BenchCell& (*cell)(), sim::RenderPath path) {
  BenchCell& b = cell();
  for (auto _ : state)
    benchmark::DoNotOptimize(b.cell->renderer().render(kCamera, path).pixels.data());
  state.counters["fps"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_Render_ProjectPath(benchmark::State& s) {
  render(s, default_cell, sim::RenderPath::kDirect);
}
void BM_Render_MujocoOffscreen_ProjectQuality(benchmark::State& s) {
  render(s, default_cell, sim::RenderPath::kMujocoOffscreen);
}
void BM_Render_MujocoOffscreen_MujocoDefaults(benchmark::State& s) {
  render(s, mujoco_defaults_cell, sim::RenderPath::kMujocoOffscreen);
}
void BM_Render_ProjectPath_MujocoDefaults(benchmark::State& s) {
  render(s, mujoco_defaults_cell, sim::RenderPath::kDirect);
}

BENCHMARK(BM_Render_ProjectPath)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Render_MujocoOffscreen_ProjectQuality)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Render_MujocoOffscreen_MujocoDefaults)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Render_ProjectPath_MujocoDefaults)->Unit(benchmark::kMillisecond)->UseRealTime();

void render_timed(benchmark::State& state, const sim::SensorTiming& timing) {
  BenchCell& b = default_cell();
  sim::World& world = b.cell->world();
  const sim::StateAt state_at = [&](double) { world.forward(); };
  for (auto _ : state)
    benchmark::DoNotOptimize(
        sim::render_timed(b.cell->renderer(), kCamera, timing, state_at).pixels.data());
  const int height = b.scenario.cameras.at(kCamera).height_px;
  state.counters["renders"] = static_cast<double>(sim::frame_instants_ms(timing, height).size());
  state.counters["fps"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

sim::SensorTiming timing(double exposure_ms, double line_time_us) {
  sim::SensorTiming t;
  t.exposure_ms = exposure_ms, t.line_time_us = line_time_us;
  return t;
}

void BM_RenderTimed_Still(benchmark::State& s) {
  render_timed(s, timing(0.0, 0.0));
}
void BM_RenderTimed_Exposure8ms(benchmark::State& s) {
  render_timed(s, timing(8.0, 0.0));
}
void BM_RenderTimed_RollingShutter30us(benchmark::State& s) {
  render_timed(s, timing(0.0, 30.0));
}
void BM_RenderTimed_Exposure8msRollingShutter30us(benchmark::State& s) {
  render_timed(s, timing(8.0, 30.0));
}

BENCHMARK(BM_RenderTimed_Still)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_RenderTimed_Exposure8ms)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_RenderTimed_RollingShutter30us)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_RenderTimed_Exposure8msRollingShutter30us)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
}  // namespace sm7::bench
