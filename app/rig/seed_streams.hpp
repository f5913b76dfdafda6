#pragma once
// The purposes a trial draws random numbers for, each its own stream of derived seeds
// (core/seeds.hpp), so adding a draw of one kind never shifts another.
#include <cstdint>

#include "controller/look.hpp"
#include "core/seeds.hpp"

namespace sm7::app {

// kToolImage, kTargetImage, kCalibrationImage: a look's sensor noise, derive_seed(trial seed,
// {stream, index, camera}); kCameraJitter: a moving camera's pose error per frame,
// derive_seed(trial seed, {kCameraJitter, jitter look, index, camera}) (LookSeeds below).
enum class SeedStream : std::uint64_t {
  kToolImage = 1,
  kTargetImage = 2,
  kTargetProjection = 3,
  kCameraJitter = 4,
  kCalibrationImage = 5
};

// Where a look's draws sit in those streams. The target look: kTargetImage, jitter look 1, index 0;
// trajectory step k: kToolImage, jitter look 0, index k; refinement round r: kToolImage, jitter look
// 0, index steps + r (a refinement look counts on from the trajectory's steps); calibration pose i:
// kCalibrationImage, jitter look 2, index i.
struct LookSeeds {
  SeedStream image = SeedStream::kToolImage;
  std::uint64_t jitter_look = 0;
  std::uint64_t index = 0;
};

inline LookSeeds look_seeds(const controller::Look& look, int trajectory_steps) {
  const auto i = static_cast<std::uint64_t>(look.index);
  switch (look.kind) {
    case controller::LookKind::kCalibration:
      return {SeedStream::kCalibrationImage, 2, i};
    case controller::LookKind::kTarget:
      return {SeedStream::kTargetImage, 1, 0};
    case controller::LookKind::kTrajectory:
      return {SeedStream::kToolImage, 0, i};
    case controller::LookKind::kRefinement:
      return {SeedStream::kToolImage, 0, static_cast<std::uint64_t>(trajectory_steps) + i};
  }
  return {};
}

// The seed of camera `camera`'s sensor noise in the look.
inline std::uint64_t image_seed(std::uint64_t trial_seed, const controller::Look& look,
                                int trajectory_steps, int camera) {
  const LookSeeds s = look_seeds(look, trajectory_steps);
  return derive_seed(trial_seed, {static_cast<std::uint64_t>(s.image), s.index,
                                  static_cast<std::uint64_t>(camera)});
}

}  // namespace sm7::app
