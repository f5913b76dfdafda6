// Dataset throughput: one three-camera sample of scenes/datasets/occlusion.yaml, made whole in one
// process on one core (the scene built for the sample's drawn cameras and obstacles, the robot
// driven to its pose through physics, the unoccluded and occluded segmentation renders, three
// images with sensor noise, detection, labels, PNG encoding), cycling through the sample indices.
// The counter images_per_s is per core: `dataset --jobs J` runs J such processes.
#include <benchmark/benchmark.h>

#include "app/dataset/sample.hpp"
#include "app/rig/sim_setup.hpp"
#include "app/scenario/dataset_spec.hpp"
#include "core/data_dir.hpp"
#include "sim/renderer.hpp"
#include "sim/world.hpp"

namespace sm7::bench {
namespace {

void BM_DatasetSample_ThreeCameras(benchmark::State& state) {
  const app::DatasetSpec spec =
      app::load_dataset_spec(data_dir() + "/scenes/datasets/occlusion.yaml");
  auto detector = app::make_dataset_detector();
  int index = 0, images = 0;
  for (auto _ : state) {
    const app::SampleFiles s = app::make_sample(spec, index, detector);
    images += static_cast<int>(s.images.size());
    index = (index + 1) % spec.samples;
    benchmark::DoNotOptimize(s.images.data());
  }
  state.counters["images_per_s"] = benchmark::Counter(images, benchmark::Counter::kIsRate);
}

BENCHMARK(BM_DatasetSample_ThreeCameras)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(30);

// The part of a sample spent building its scene: a sample's cameras and obstacles are drawn, so
// each builds its own MJCF scene (tag textures, compile) and renderer (GL context, textures
// uploaded).
void BM_DatasetSample_SceneBuild(benchmark::State& state) {
  const app::DatasetSpec spec =
      app::load_dataset_spec(data_dir() + "/scenes/datasets/occlusion.yaml");
  const sim::SceneSpec scene = app::scene_spec_for(spec.scene);
  for (auto _ : state) {
    sim::World world(scene);
    sim::Renderer renderer(world);
    benchmark::DoNotOptimize(world.model());
  }
}

BENCHMARK(BM_DatasetSample_SceneBuild)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(20);

}  // namespace
}  // namespace sm7::bench
