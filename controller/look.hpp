#pragma once
// A look: one moment of a trial's timeline at which every camera takes a frame. The trial's order
// is the vision control loop's (controller/vision_control_loop.hpp; docs/methods.md, "One trial's
// timeline"):
//   calibration looks (a method that asks for them) -> the target look -> the trajectory's steps
//   -> the refinement looks -> the placement (no look).
// A camera's pose and the obstacles of a look are functions of the look (app/rig/camera_poses.hpp,
// app/rig/sim_rig.hpp), so every look sees the cell as it is at its moment.
#include <compare>

namespace sm7::controller {

// In timeline order: a look of an earlier kind comes before every look of a later kind.
enum class LookKind {
  kCalibration = 0,  // calibration pose i of the method's calibration moves
  kTarget = 1,       // the target marker, once, before any motion of the task
  kTrajectory = 2,   // trajectory step k
  kRefinement = 3,   // refinement round r, after the trajectory
};
const char* to_string(LookKind kind);

struct Look {
  LookKind kind = LookKind::kTrajectory;
  // calibration pose i, trajectory step k, refinement round r; 0 for the target look
  int index = 0;

  static constexpr Look calibration(int i) { return {LookKind::kCalibration, i}; }
  static constexpr Look target() { return {LookKind::kTarget, 0}; }
  static constexpr Look trajectory(int k) { return {LookKind::kTrajectory, k}; }
  static constexpr Look refinement(int r) { return {LookKind::kRefinement, r}; }

  // Timeline order: by kind, then by index.
  friend constexpr auto operator<=>(const Look&, const Look&) = default;
  // Whether the look is at trajectory step k or after it on the timeline (k >= 0): the trajectory's
  // steps from k on and every refinement look; the target look only for k = 0 (it is made at the
  // trajectory's start, before step 0 moves anything); a calibration look never.
  constexpr bool from_step(int k) const {
    switch (kind) {
      case LookKind::kCalibration:
        return false;
      case LookKind::kTarget:
        return k <= 0;
      case LookKind::kTrajectory:
        return index >= k;
      case LookKind::kRefinement:
        return true;
    }
    return false;
  }
};

}  // namespace sm7::controller
