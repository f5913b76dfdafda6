#pragma once
// The MuJoCo world of one scene: the constant model (mjModel) and its working data (mjData).
// Non-copyable; one per worker. Positions at this API are millimetres (converted in sim/units.hpp).
#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "sim/camera_motion.hpp"
#include "sim/scene_builder.hpp"
#include "sim/scene_spec.hpp"

namespace sm7::sim {

class World {
 public:
  explicit World(const SceneSpec& spec);
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  const mjModel* model() const { return model_; }
  mjData* data() { return data_; }
  const mjData* data() const { return data_; }
  const SceneSpec& spec() const { return spec_; }
  // The scene's files as World(spec()) would build them (made again on demand after update()).
  const SceneFiles& files() const;

  // Makes this world the one World(next) would build, in place, when next has the same structure
  // (same_structure below): the cameras' poses, fields of view and lenses, the obstacles' shapes,
  // sizes, greys and emission, the headlight, the floor and background textures' pixels, the key
  // light and the tag's size. The new values come from MuJoCo's compiler, run on those parts alone
  // (build_scene_parts_files), and mj_setConst recomputes what the model derives from them, so the
  // model is exactly the one a rebuild compiles. The data are reset (reset()). Returns whether a
  // texture's pixels changed. Throws std::invalid_argument when the structures differ.
  //
  // This is the one place that says what a scene change invalidates, through the revisions below;
  // nobody else clears or uploads anything. What is derived from a world checks them itself before
  // each use: a Renderer uploads its textures again, and forgets its kept frames, when
  // texture_revision() moved, and keeps each camera's render plan with the camera values it was
  // made from (sim/render_plan.hpp); kept moves are of one revision() (sim/move_memo.hpp).
  bool update(const SceneSpec& next);

  // The model's values as a number no other model of this process has had: new for every World
  // and after every update().
  std::uint64_t revision() const { return revision_; }
  // The same for the textures' pixels alone: new for every World and after an update() that
  // changed them.
  std::uint64_t texture_revision() const { return texture_revision_; }

  int camera_count() const { return model_->ncam; }
  int body_id(const std::string& name) const;    // throws if there is no such body
  int geom_id(const std::string& name) const;    // throws if there is no such geom

  // Move a mocap body (an obstacle or the target marker) so that its origin is at p_W (mm), with
  // orientation R_WB (default: aligned with the world), or park it below the floor.
  void place_mocap(const std::string& body, const Eigen::Vector3d& p_W_mm,
                   const Eigen::Matrix3d& R_WB = Eigen::Matrix3d::Identity());
  void park_mocap(const std::string& body);

  // Recompute positions (mj_forward) after anything was moved by hand.
  void forward();

  // Back to the state just after loading: robot at qpos0, at rest, every mocap body parked, every
  // camera where the scene put it.
  void reset();

  // A camera's pose (OpenCV frame C, sim/camera_motion.hpp) set in the model between frames (a
  // camera that moves); forward() makes it current. The pose is model data, not mjData, so the
  // World keeps the scene's own poses to restore: restore_camera_pose(camera) puts one back
  // exactly, reset() all of them, restore_state() those of the saved state.
  void set_camera_pose(int camera, const CameraPose& pose);
  void restore_camera_pose(int camera);
  CameraPose nominal_camera_pose(int camera) const;  // the scene's own pose

  // The whole working data now (mj_copyData) with the cameras' poses, and back to them exactly: the
  // same physics and the same images after.
  struct State {
    std::shared_ptr<const mjData> data;
    std::vector<mjtNum> cam_pos, cam_quat;
  };
  State save_state() const;
  void restore_state(const State& state);

  // The tool point P (the model's site "P") in world coordinates, mm.
  Eigen::Vector3d tool_point_mm() const;

 private:
  int mocap_index(const std::string& body) const;
  void apply_appearance();
  int world_camera(int camera) const;    // camera, checked to be a camera fixed in the world
  static std::uint64_t next_revision();  // a revision no model of the process has had yet

  // The compiled model's own key light and tool tag, before apply_appearance changed them.
  struct ModelAppearance {
    std::vector<double> light_dir, tag_size;
    std::vector<float> light_diffuse;
    double tag_rbound = 0.0;
  };

  SceneSpec spec_;
  mutable std::optional<SceneFiles> files_;
  ModelAppearance model_appearance_;
  mjModel* model_ = nullptr;
  mjData* data_ = nullptr;
  std::vector<mjtNum> nominal_cam_pos_, nominal_cam_quat_;  // the scene's camera poses
  std::uint64_t revision_ = 0, texture_revision_ = 0;
};

// Compiles a scene's files (build_scene_files, or build_scene_parts_files) with MuJoCo; throws with
// the compiler's message. The caller owns the model (mj_deleteModel).
mjModel* load_scene_model(const SceneFiles& files, const std::string& models_dir);

// Whether World::update can turn a world of `built` into one of `next`: the same cameras (names and
// image sizes, which size the model's off-screen buffer; poses, fields of view, intrinsics and
// distortion may differ), the same obstacles (names; shapes, sizes and greys may differ), the same
// target marker and tag ids, the same models folder, and a floor texture and a background texture
// in both or in neither. Anything else (another number of bodies, cameras or textures) needs a new
// World.
bool same_structure(const SceneSpec& built, const SceneSpec& next);

// MuJoCo warnings and errors raised since the last call (MuJoCo reports them through global hooks,
// which sim/ installs once). Tests use it to fail on any warning.
std::vector<std::string> take_mujoco_warnings();

}  // namespace sm7::sim
