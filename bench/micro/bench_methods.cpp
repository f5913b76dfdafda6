// Each estimation method's own work after the trajectory (docs/methods.md): the final estimate from
// 21 trajectory samples per camera, plus the extra looks' samples a method adds (3 refinement looks
// near the target for refine and flattened, the 27 calibration poses for pinhole). The samples are
// the default scene's ground-truth projections with seeded 0.1 px noise, so no rendering is timed.
//
// With SM7_BENCH_PLUGIN=PATH (a method plug-in, e.g. the tree's tests/app/plugin/plugins/lib/
// libgood.so, examples/method_plugin/), the library is loaded first and its methods are timed the
// same way (BM_MethodEstimate/mylab_paper beside BM_MethodEstimate/paper: the same class, built in
// and from a plug-in), and BM_PluginOpen times what the loader does once per process (dlopen, the
// entry points, the methods' specs), on a fresh copy of the file each time.
#include <benchmark/benchmark.h>

#include <dlfcn.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>

#include "app/plugin/plugin_loader.hpp"
#include "bench/micro/bench_fixture.hpp"
#include "controller/method_plugin.hpp"
#include "controller/method_registry.hpp"
#include "controller/pinhole_method.hpp"
#include "core/random.hpp"
#include "sim/camera_geometry.hpp"

namespace sm7::bench {
namespace {

struct MethodWork {
  std::vector<std::vector<controller::MethodSample>> samples;
  std::vector<controller::Observation> target;
  controller::JointSet initial;
};

MethodWork method_work(const std::string& name) {
  BenchCell& b = default_cell();
  const auto& traj = b.scenario.trajectory;
  CounterRng rng(20261213);
  std::vector<Eigen::Vector3d> points;
  for (const auto& q : traj) points.push_back(controller::forward_kinematics(q));
  const int n = static_cast<int>(points.size());
  std::vector<Eigen::Vector3d> extra, calibration;
  if (name == "refine" || name == "flattened") {
    for (int k = 0; k < 3; ++k)
      extra.push_back(b.scenario.target_mm + Eigen::Vector3d(0, 0, 0.1 * k));
  } else if (name == "pinhole") {
    Eigen::Vector3d lo = points[0], hi = points[0];
    for (const auto& p : points) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
    calibration = controller::calibration_grid(lo, hi, 3, 20.0);
  }
  MethodWork w;
  const int cams = b.cell->world().camera_count();
  w.samples.resize(cams);
  for (int c = 0; c < cams; ++c) {
    const sim::CameraGeometry g = sim::camera_geometry(b.cell->world(), c);
    auto seen = [&](const Eigen::Vector3d& p) {
      const std::optional<Eigen::Vector2d> px = g.project(p);
      if (!px) throw std::logic_error("bench_methods: a sample point behind a camera");
      return Eigen::Vector2d(*px + 0.1 * Eigen::Vector2d(rng.normal(), rng.normal()));
    };
    // In the timeline's order: calibration looks, trajectory, refinement looks.
    for (size_t k = 0; k < calibration.size(); ++k) {
      w.samples[c].push_back({controller::Look::calibration(static_cast<int>(k)), calibration[k],
                              seen(calibration[k])});
    }
    for (int i = 0; i < n; ++i) {
      w.samples[c].push_back({controller::Look::trajectory(i), points[i], seen(points[i])});
    }
    for (size_t k = 0; k < extra.size(); ++k) {
      w.samples[c].push_back(
          {controller::Look::refinement(static_cast<int>(k)), extra[k], seen(extra[k])});
    }
    w.target.push_back(seen(b.scenario.target_mm));
  }
  w.initial = traj.back();
  return w;
}

void BM_MethodEstimate(benchmark::State& state, const std::string& name) {
  const MethodWork w = method_work(name);
  const controller::EstimationContext context;
  const auto method =
      controller::make_method({name, {}}, app::camera_knowledge(default_cell().scenario));
  // As the loop asks: the calibration moves first (pinhole takes its tool yaw from the plan).
  method->calibration_moves(default_cell().scenario.trajectory, context);
  for (auto _ : state) {
    const controller::MethodEstimate e =
        method->estimate({w.samples, w.target, w.initial}, context);
    if (!e.target || !e.target->ok()) state.SkipWithError("the estimate did not converge");
    benchmark::DoNotOptimize(e.target);
  }
}

// The loader's once-per-process work on `path`: dlopen (RTLD_NOW | RTLD_LOCAL), both entry points,
// the specs. Each iteration opens a fresh copy (a file dlopen has not seen), closed untimed.
void BM_PluginOpen(benchmark::State& state, const std::string& path) {
  namespace fs = std::filesystem;
  const fs::path dir =
      fs::temp_directory_path() / ("sm7bench-plugin-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  long copy = 0;
  for (auto _ : state) {
    state.PauseTiming();
    const fs::path file = dir / ("lib" + std::to_string(copy++) + ".so");
    fs::copy_file(path, file);
    state.ResumeTiming();
    void* handle = ::dlopen(file.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle) {
      state.SkipWithError(::dlerror());
      break;
    }
    const auto version = reinterpret_cast<controller::PluginApiVersionFunction>(
        ::dlsym(handle, controller::kPluginApiVersionSymbol));
    const auto fill = reinterpret_cast<controller::PluginMethodsFunction>(
        ::dlsym(handle, controller::kPluginMethodsSymbol));
    if (!version || !fill || version() != SM7_METHOD_API_VERSION) {
      state.SkipWithError("not a method plug-in of this interface version");
      break;
    }
    std::vector<controller::MethodSpec> specs;
    fill(&specs);
    benchmark::DoNotOptimize(specs.data());
    state.PauseTiming();
    specs.clear();  // its code is the library's: destroyed before the library is closed
    ::dlclose(handle);
    fs::remove(file);
    state.ResumeTiming();
  }
  fs::remove_all(dir);
}

const bool registered = [] {
  if (const char* plugin = std::getenv("SM7_BENCH_PLUGIN")) {
    try {
      app::load_plugin(plugin, "SM7_BENCH_PLUGIN");
    } catch (const std::exception& e) {
      std::fprintf(stderr, "sm7bench: %s\n", e.what());
      std::exit(2);
    }
    benchmark::RegisterBenchmark("BM_PluginOpen", BM_PluginOpen, std::string(plugin))
        ->Unit(benchmark::kMillisecond);
  }
  for (const auto& m : controller::method_registry()) {
    benchmark::RegisterBenchmark(("BM_MethodEstimate/" + m.name).c_str(), BM_MethodEstimate, m.name)
        ->Unit(benchmark::kMicrosecond);
  }
  return true;
}();

}  // namespace
}  // namespace sm7::bench
