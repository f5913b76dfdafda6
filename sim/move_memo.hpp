#pragma once
// An exact memo of the servo's moves, so that noise trials do not simulate again the trajectory an
// earlier trial simulated.
//
// A move (SimRobot::move_to) is a function of the command, the drive's own state (setpoint and
// integral action) and options, and MuJoCo's physics state: the time, qpos, qvel, act, the
// solver's warm start, ctrl, the applied forces, the mocap poses and the user data (what later
// MuJoCo versions save as the full physics state, mj_getState; everything else in mjData is
// computed from these by mj_forward). An entry is found only for a move from the same command,
// drive state and options, and physics state, byte for byte; it gives the physics state the move
// left, the drive's state and the move's result. A move ends with mj_forward (simulated or found),
// so what it leaves in mjData is the same either way.
//
// An entry is of one model: the memo belongs to one World whose model does not change (a trial
// cell's).
//
// Our own code: MuJoCo 2.2.2 has no state save and compare (mj_getState came later).
#include <mujoco/mujoco.h>

#include <cstddef>
#include <string>

#include "sim/bounded_memo.hpp"
#include "sim/robot.hpp"

namespace sm7::sim {

// What a move left behind.
struct MoveAfter {
  std::string physics;             // MoveMemo::physics_state() after the move
  JointVector setpoint, integral;  // the drive's state, MuJoCo units
  MoveResult result;
};

class MoveMemo : public BoundedMemo<MoveAfter> {
 public:
  using After = MoveAfter;

  // Holds entries (keys and values) up to capacity_bytes; a full memo keeps what it has.
  explicit MoveMemo(std::size_t capacity_bytes) : BoundedMemo(capacity_bytes) {}

  // The physics state of d (the arrays above, byte for byte).
  static std::string physics_state(const mjModel* m, const mjData* d);
  // Puts a physics state back into d and runs mj_forward.
  static void restore(const mjModel* m, mjData* d, const std::string& physics);

  // The key of a move to command by the drive (setpoint, integral, options) from d's state.
  static std::string key(const mjModel* m, const mjData* d, const JointVector& command,
                         const JointVector& setpoint, const JointVector& integral,
                         const ServoOptions& options);

  // Keeps what the move from key left (find() gives it back).
  void insert(std::string key, After after) {
    const std::size_t bytes = key.size() + after.physics.size() + sizeof(After);
    BoundedMemo::insert(std::move(key), std::move(after), bytes);
  }
};

}  // namespace sm7::sim
