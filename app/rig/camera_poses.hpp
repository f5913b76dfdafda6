#pragma once
// Which pose each camera has in a frame of a trial: the one place the scene's cameras are moved
// (sim/camera_motion.hpp has the arithmetic, World::set_camera_pose puts a pose into MuJoCo). A
// camera without a bump or jitter is never touched, so its images stay bit for bit those of a
// scene without the keys.
#include <cstdint>

#include "app/scenario/scenario.hpp"
#include "sim/camera_motion.hpp"
#include "sim/world.hpp"

namespace sm7::app {

// The two kinds of look: the tool's at trajectory step `step` (or a method's look past it), and the
// target's, made once before the trajectory and counted as step 0.
enum class Look : std::uint64_t { kTool = 0, kTarget = 1 };

// The seed of camera `camera`'s jitter in the look (SeedStream::kCameraJitter).
std::uint64_t jitter_seed(std::uint64_t trial_seed, Look look, int step, int camera);

// Camera `camera`'s pose in the look: sim::camera_pose_at from the world's nominal pose.
sim::CameraPose look_camera_pose(const sim::World& world, const Scenario& s,
                                 std::uint64_t trial_seed, Look look, int step, int camera);

// Sets every moving camera's pose for the look (a camera back on its own pose before its bump and
// without jitter is restored exactly); call world.forward() after.
void apply_camera_poses(sim::World& world, const Scenario& s, std::uint64_t trial_seed, Look look,
                        int step);

}  // namespace sm7::app
