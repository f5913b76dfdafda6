#include "app/rig/camera_poses.hpp"

#include "app/rig/seed_streams.hpp"
#include "core/seeds.hpp"

namespace sm7::app {

std::uint64_t jitter_seed(std::uint64_t trial_seed, const Scenario& s, const controller::Look& look,
                          int camera) {
  const LookSeeds k = look_seeds(look, static_cast<int>(s.trajectory.size()));
  return derive_seed(trial_seed, {static_cast<std::uint64_t>(SeedStream::kCameraJitter),
                                  k.jitter_look, k.index, static_cast<std::uint64_t>(camera)});
}

namespace {
bool bumped(const sim::CameraMotion& m, const controller::Look& look) {
  return m.bump && look.from_step(m.bump->at_step);
}
}  // namespace

sim::CameraPose look_camera_pose(const sim::World& world, const Scenario& s,
                                 std::uint64_t trial_seed, const controller::Look& look,
                                 int camera) {
  const sim::CameraMotion m = camera_motion(s, camera);
  return sim::camera_pose_at(world.nominal_camera_pose(camera), m, bumped(m, look),
                             jitter_seed(trial_seed, s, look, camera));
}

void apply_camera_poses(sim::World& world, const Scenario& s, std::uint64_t trial_seed,
                        const controller::Look& look) {
  for (int c = 0; c < world.camera_count(); ++c) {
    const sim::CameraMotion m = camera_motion(s, c);
    if (!m.moves()) continue;
    if (!bumped(m, look) && !m.jitter.any()) {
      world.restore_camera_pose(c);
    } else {
      world.set_camera_pose(c, look_camera_pose(world, s, trial_seed, look, c));
    }
  }
}

}  // namespace sm7::app
