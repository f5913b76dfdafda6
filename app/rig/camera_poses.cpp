#include "app/rig/camera_poses.hpp"

#include "app/rig/seed_streams.hpp"
#include "core/seeds.hpp"

namespace sm7::app {

std::uint64_t jitter_seed(std::uint64_t trial_seed, Look look, int step, int camera) {
  return derive_seed(trial_seed, {static_cast<std::uint64_t>(SeedStream::kCameraJitter),
                                  static_cast<std::uint64_t>(look), static_cast<std::uint64_t>(step),
                                  static_cast<std::uint64_t>(camera)});
}

namespace {
int look_step(Look look, int step) {
  return look == Look::kTarget ? 0 : step;
}
}  // namespace

sim::CameraPose look_camera_pose(const sim::World& world, const Scenario& s,
                                 std::uint64_t trial_seed, Look look, int step, int camera) {
  return sim::camera_pose_at(world.nominal_camera_pose(camera), camera_motion(s, camera),
                             look_step(look, step), jitter_seed(trial_seed, look, step, camera));
}

void apply_camera_poses(sim::World& world, const Scenario& s, std::uint64_t trial_seed, Look look,
                        int step) {
  for (int c = 0; c < world.camera_count(); ++c) {
    const sim::CameraMotion m = camera_motion(s, c);
    if (!m.moves()) continue;
    const bool bumped = m.bump && look_step(look, step) >= m.bump->at_step;
    if (!bumped && !m.jitter.any()) {
      world.restore_camera_pose(c);
    } else {
      world.set_camera_pose(c, look_camera_pose(world, s, trial_seed, look, step, c));
    }
  }
}

}  // namespace sm7::app
