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
// An entry is of one model: the key holds the world's revision (World::revision, new for every
// World and after every World::update), and the memo keeps the moves of one revision only
// (of_model: a move of another model forgets the rest), so a memo shared by the worlds a cell
// becomes never gives a move of another model.
//
// Our own code: MuJoCo 2.2.2 has no state save and compare (mj_getState came later).
#include <mujoco/mujoco.h>

#include <cstddef>
#include <cstdint>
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

  // The key of a move to command by the drive (setpoint, integral, options) from the world's state,
  // in its model's revision.
  static std::string key(const World& world, const JointVector& command,
                         const JointVector& setpoint, const JointVector& integral,
                         const ServoOptions& options);

  // Makes this the memo of the model of `revision`: what it kept of another is forgotten.
  void of_model(std::uint64_t revision) {
    if (revision == revision_) return;
    clear();
    revision_ = revision;
  }

  // Keeps what the move from key left (find() gives it back).
  void insert(std::string key, After after) {
    const std::size_t bytes = key.size() + after.physics.size() + sizeof(After);
    BoundedMemo::insert(std::move(key), std::move(after), bytes);
  }

 private:
  std::uint64_t revision_ = 0;  // no World has revision 0
};

}  // namespace sm7::sim
