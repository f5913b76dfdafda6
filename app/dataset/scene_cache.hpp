#pragma once
// The scenes a dataset worker has built, kept from one sample to the next: a sample whose scene has
// the structure of one already built (sim::same_structure: the same cameras and image sizes, the
// same obstacle bodies, textures in the same places) gets that World updated in place
// (sim::World::update; its Renderer follows by itself: textures, plans and frames, sim/renderer.hpp)
// instead of a new World and a new GL context; any other sample builds a new scene. The model is
// exactly the one a new World compiles, so the dataset's files are byte for byte those of a scene
// built per sample (tests/app/dataset/render_test_scene_cache_reuse.cpp).
#include <memory>
#include <vector>

#include "sim/renderer.hpp"
#include "sim/scene_spec.hpp"
#include "sim/world.hpp"

namespace sm7::app {

class SceneCache {
 public:
  // At most this many scenes (one per structure: a spec with obstacles.count [0, 2] has three); the
  // least recently used goes first. Each holds a GL context and its buffers.
  static constexpr std::size_t kMaxScenes = 4;

  struct Scene {
    sim::World& world;
    sim::Renderer& renderer;
  };
  // A world showing `scene` just after loading (robot at qpos0, at rest, mocap bodies parked), and
  // its renderer.
  Scene get(const sim::SceneSpec& scene);

  std::size_t built() const { return built_; }  // scenes built so far (the rest were updates)

 private:
  struct Entry {
    std::unique_ptr<sim::World> world;
    std::unique_ptr<sim::Renderer> renderer;
  };
  std::vector<Entry> entries_;  // the most recently used last
  std::size_t built_ = 0;
};

}  // namespace sm7::app
