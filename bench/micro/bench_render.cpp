// One 640 x 480 camera frame of the default scene (cam_centre, robot at the middle of the
// trajectory), rendered to an 8-bit grey image: the project's path (straight into the OSMesa
// buffer) beside MuJoCo's standard off-screen path (mjFB_OFFSCREEN + mjr_readPixels), each on the
// project's scene (no MSAA, no shadow map) and on the scene with MuJoCo's default <quality> (4x
// MSAA, 4096² shadow map). The renderer draws no shadows in either (mjRND_SHADOW off,
// sim/renderer.cpp), so the shadow map is allocated but not drawn. The GL back end is the process's
// (sim/gl_backend.hpp): `MUJOCO_GL=egl build/sm7bench --benchmark_filter=BM_Render` measures EGL,
// where the project's path draws into MuJoCo's off-screen buffer and reads it back.
#include <benchmark/benchmark.h>

#include "bench/micro/bench_fixture.hpp"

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

}  // namespace
}  // namespace sm7::bench
