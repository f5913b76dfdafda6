// Each estimation method's own work after the trajectory (docs/methods.md): the final estimate from
// 21 trajectory samples per camera, plus the extra looks' samples a method adds (3 refinement looks
// near the target for refine and flattened, the 27 calibration poses for pinhole). The samples are
// the default scene's ground-truth projections with seeded 0.1 px noise, so no rendering is timed.
#include <benchmark/benchmark.h>

#include <optional>
#include <stdexcept>

#include "bench/micro/bench_fixture.hpp"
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

const bool registered = [] {
  for (const auto& m : controller::method_registry()) {
    benchmark::RegisterBenchmark(("BM_MethodEstimate/" + m.name).c_str(), BM_MethodEstimate, m.name)
        ->Unit(benchmark::kMicrosecond);
  }
  return true;
}();

}  // namespace
}  // namespace sm7::bench
