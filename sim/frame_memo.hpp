#pragma once
// An exact memo of a renderer's grey frames, so that noise trials do not draw again what an earlier
// trial drew.
//
// A frame is a function of what mjr_render reads: the scene mjv_updateScene made (its geoms, lights,
// skins, the GL cameras with their frusta, the rendering flags and the model transform), the GL
// context (the model's meshes and textures) and the camera's render plan (its size, frustum and
// remap: a function of the plan's inputs, sim/render_plan.hpp). The key holds the camera's index,
// the plan's inputs and every value of the scene mjr_render reads byte for byte (floats as their
// bits; not the two fields it computes itself, frame_memo.cpp), so a frame is found only for a
// scene and a plan equal to those it was drawn with in every value the renderer reads; the renderer
// clears the memo whenever it uploads its textures again (sim/renderer.hpp). Noise trials of a scenario move the robot along the same
// trajectory and see the same states bit for bit, so from the second trial on their looks are found
// here (tests/sim/render_test_frame_memo.cpp: a found frame equals a new render).
//
// Our own code: MuJoCo 2.2.2 has no scene comparison, and a hash alone could collide; the full key
// is compared.
#include <mujoco/mujoco.h>

#include <cstddef>
#include <string>

#include "core/gray_image.hpp"
#include "sim/bounded_memo.hpp"
#include "sim/render_plan.hpp"

namespace sm7::sim {

class FrameMemo : public BoundedMemo<GrayImage> {
 public:
  // Holds frames (their keys and pixels) up to capacity_bytes; a full memo keeps what it has and
  // stores nothing more.
  explicit FrameMemo(std::size_t capacity_bytes) : BoundedMemo(capacity_bytes) {}

  // Every value of `scene` that mjr_render reads, with the camera's index and the inputs of the
  // plan it is drawn with: equal keys, equal frames.
  static std::string key(int camera, const PlanInputs& plan, const mjvScene& scene);

  // Keeps frame under key (find() gives it back).
  void insert(std::string key, const GrayImage& frame) {
    const std::size_t bytes = key.size() + frame.pixels.size();
    BoundedMemo::insert(std::move(key), frame, bytes);
  }
};

}  // namespace sm7::sim
