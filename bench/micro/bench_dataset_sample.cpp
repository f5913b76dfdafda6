// Dataset throughput: one three-camera sample of scenes/datasets/occlusion.yaml, made whole in one
// process on one core (the scene made for the sample's drawn cameras and obstacles, the robot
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

// As a dataset worker makes them: a scene of a structure already built is updated in place
// (app/dataset/scene_cache.hpp); arg 1: a new scene per sample, as before the cache.
void BM_DatasetSample_ThreeCameras(benchmark::State& state) {
  const app::DatasetSpec spec =
      app::load_dataset_spec(data_dir() + "/scenes/datasets/" +
                             (state.range(1) ? "appearance.yaml" : "occlusion.yaml"));
  auto detector = app::make_dataset_detector();
  app::SceneCache scenes;
  int index = 0, images = 0;
  for (auto _ : state) {
    const app::SampleFiles s = state.range(0) ? app::make_sample(spec, index, detector)
                                              : app::make_sample(spec, index, detector, scenes);
    images += static_cast<int>(s.images.size());
    index = (index + 1) % spec.samples;
    benchmark::DoNotOptimize(s.images.data());
  }
  state.counters["images_per_s"] = benchmark::Counter(images, benchmark::Counter::kIsRate);
}

BENCHMARK(BM_DatasetSample_ThreeCameras)
    ->ArgNames({"new_scene", "appearance"})
    ->Args({0, 0})
    ->Args({1, 0})
    ->Args({0, 1})
    ->Args({1, 1})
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
