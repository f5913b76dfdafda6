#pragma once
// The purposes a trial draws random numbers for, each its own stream of derived seeds
// (core/seeds.hpp), so adding a draw of one kind never shifts another.
#include <cstdint>

#include "core/seeds.hpp"

namespace sm7::app {

// kCameraJitter: a moving camera's pose error per frame, derive_seed(trial seed, {kCameraJitter,
// look, step, camera}) with look 0 for the tool's looks, 1 for the target's (app/rig/camera_poses).
enum class SeedStream : std::uint64_t {
  kToolImage = 1,
  kTargetImage = 2,
  kTargetProjection = 3,
  kCameraJitter = 4
};

}  // namespace sm7::app
