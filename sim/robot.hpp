#pragma once
// The simulated SM7's servo drives and encoders. A commanded joint set is reached and held by the
// physics (MuJoCo position actuators plus the drive's integral action), never by writing qpos.
//
// Joint vectors here are (θ1 rad, θ2 rad, d3 mm, θ4 rad): the controller's units; sim/units.hpp
// converts d3 to metres for MuJoCo.
#include <Eigen/Core>
#include <vector>

#include "sim/world.hpp"

namespace sm7::sim {

using JointVector = Eigen::Vector4d;  // θ1 [rad], θ2 [rad], d3 [mm], θ4 [rad]

class MoveMemo;  // sim/move_memo.hpp

struct ServoOptions {
  // Setpoint ramp: the drive moves its setpoint along a quintic (zero velocity and acceleration at
  // both ends) taking max(min_move_s, |Δq_i| / speed_i) seconds.
  double min_move_s = 0.15;
  double speed_rad_s = 3.0;
  double speed_mm_s = 800.0;
  // Integral action (1/s) on top of MuJoCo's proportional position servo and the joints' damping;
  // it removes the steady-state droop of the vertical axis under gravity (≈ 0.47 mm with kp alone).
  double integral_gain_per_s = 30.0;
  // Settling: after the ramp, every joint within position_tol of the command and slower than
  // velocity_tol, continuously for hold_s. Revolute 1e-6 rad is 0.00065 mm at the arm's 650 mm reach.
  double position_tol_rad = 1e-6;
  double position_tol_mm = 1e-4;
  double velocity_tol_rad_s = 1e-4;
  double velocity_tol_mm_s = 1e-2;
  double hold_s = 0.05;
  double max_settle_s = 4.0;  // after the ramp; beyond it the move reports settled = false
  // Encoder resolution: 2^20 counts per revolution for the rotary axes (5.99e-6 rad, 0.000343°,
  // 0.0039 mm at 650 mm reach) and 0.1 µm for the linear axis.
  double encoder_counts_per_rev = 1048576.0;
  double encoder_resolution_mm = 1e-4;
};

struct MoveResult {
  bool settled = false;
  double sim_time_s = 0.0;  // simulated time the move took, ramp and settling
  JointVector encoders;     // quantised joint readings after the move
  JointVector residual;     // true joint position minus command after the move
};

// The physics states of a motion that does not stop (SimRobot::follow), one per physics step from
// its start (t = 0) on: what a frame exposed during the motion is drawn from and what an encoder
// sampled during it reads.
struct PathRecord {
  double dt_s = 0.0;                  // the physics step
  std::vector<Eigen::VectorXd> qpos;  // MuJoCo's qpos at j · dt_s, j = 0, 1, ...
  std::vector<JointVector> joints;    // the robot's true joints then (controller units)

  bool empty() const { return qpos.empty(); }
  double duration_s() const {
    return qpos.empty() ? 0.0 : dt_s * static_cast<double>(qpos.size() - 1);
  }
  // The true joints at t: linear between the physics steps around it, the record's first before
  // its start and its last after its end.
  JointVector joints_at(double t_s) const;
  // Puts the world in its state at t (qpos as joints_at interpolates) and calls forward(): for
  // drawing a recorded state only, never for the physics (the caller restores the world's state).
  void set_state(World& world, double t_s) const;
};

// The readings an encoder gives of true joints q (ServoOptions' resolutions, rounded to the nearest).
JointVector quantise_encoders(JointVector q, const ServoOptions& options);

class SimRobot {
 public:
  explicit SimRobot(World& world, ServoOptions options = {});

  // Ramp to the command, then hold until settled (or max_settle_s). Obstacles and other mocap
  // bodies keep their places during the move. The data's computed quantities (body poses, sites)
  // are then those of the state the move left (it ends with mj_forward).
  MoveResult move_to(const JointVector& command);

  // Follows `path` without stopping at its steps: the servo's setpoint is the cubic Hermite spline
  // through the steps, passing step k at k · step_s (Catmull-Rom tangents (q[k+1] − q[k−1]) / 2T,
  // zero at the first and last step), then held at the last step for tail_s more. The robot must
  // stand at path[0] (a move_to it, settled). Returns every physics state of the motion, t = 0 the
  // moment it leaves path[0]; the world is left in the last. Obstacles and other mocap bodies keep
  // their places. Not kept in a memo.
  PathRecord follow(const std::vector<JointVector>& path, double step_s, double tail_s);

  // From now on a move that starts from exactly the state of one kept in memo (not owned; null:
  // none) is taken from it, and each new move is kept there (sim/move_memo.hpp): the same data,
  // drive state and result as simulating it. Copies of the robot share the memo.
  void keep_moves(MoveMemo* memo) { memo_ = memo; }

  JointVector joint_positions() const;  // true (unquantised) positions
  JointVector encoders() const;         // quantised readings
  // Writes the joints' positions directly (no physics, the drive's state untouched; call
  // World::forward() after): for pictures of the arm at instants of a motion it is given (a
  // dataset's moving arm), never for control, which goes through move_to.
  void set_joint_positions(const JointVector& q);
  const ServoOptions& options() const { return options_; }

 private:
  World& world_;
  ServoOptions options_;
  int qpos_index_[4];
  int dof_index_[4];
  int actuator_[4];
  JointVector integral_ = JointVector::Zero();  // in MuJoCo units (rad, m)
  JointVector setpoint_ = JointVector::Zero();  // last command, MuJoCo units
  MoveMemo* memo_ = nullptr;
};

}  // namespace sm7::sim
