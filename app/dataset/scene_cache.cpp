#include "app/dataset/scene_cache.hpp"

#include <algorithm>

namespace sm7::app {

SceneCache::Scene SceneCache::get(const sim::SceneSpec& scene) {
  const auto same = std::find_if(entries_.begin(), entries_.end(), [&](const Entry& e) {
    return sim::same_structure(e.world->spec(), scene);
  });
  if (same != entries_.end()) {
    Entry entry = std::move(*same);
    entries_.erase(same);
    entry.world->update(scene);  // the renderer follows by itself (sim/renderer.hpp)
    entries_.push_back(std::move(entry));
  } else {
    if (entries_.size() >= kMaxScenes) entries_.erase(entries_.begin());
    Entry entry;
    entry.world = std::make_unique<sim::World>(scene);
    entry.renderer = std::make_unique<sim::Renderer>(*entry.world);
    entries_.push_back(std::move(entry));
    ++built_;
  }
  return {*entries_.back().world, *entries_.back().renderer};
}

}  // namespace sm7::app
