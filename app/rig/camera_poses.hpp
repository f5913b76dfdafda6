#pragma once
// Which pose each camera has in a look of a trial: the one place the scene's cameras are moved
// (sim/camera_motion.hpp has the arithmetic, World::set_camera_pose puts a pose into MuJoCo). The
// pose is a function of the look's moment on the trial's timeline (controller/look.hpp): a bump
// `at_step: K` moves the camera for every look from trajectory step K on (Look::from_step: the
// target look too when K = 0; a calibration look never, it is made before the task). A camera
// without a bump or jitter is never touched, so its images stay bit for bit those of a scene
// without the keys.
#include <cstdint>

#include "app/scenario/scenario.hpp"
#include "controller/look.hpp"
#include "sim/camera_motion.hpp"
#include "sim/world.hpp"

namespace sm7::app {

// The seed of camera `camera`'s jitter in the look (SeedStream::kCameraJitter, look_seeds).
std::uint64_t jitter_seed(std::uint64_t trial_seed, const Scenario& s, const controller::Look& look,
                          int camera);

// Camera `camera`'s pose in the look: sim::camera_pose_at from the world's nominal pose.
sim::CameraPose look_camera_pose(const sim::World& world, const Scenario& s,
                                 std::uint64_t trial_seed, const controller::Look& look,
                                 int camera);

// Sets every moving camera's pose for the look (a camera back on its own pose before its bump and
// without jitter is restored exactly); call world.forward() after.
void apply_camera_poses(sim::World& world, const Scenario& s, std::uint64_t trial_seed,
                        const controller::Look& look);

}  // namespace sm7::app
