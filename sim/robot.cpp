#include "sim/robot.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

#include "sim/move_memo.hpp"
#include "sim/units.hpp"

namespace sm7::sim {
namespace {

constexpr std::array<const char*, 4> kJoints{"theta1", "theta2", "d3", "theta4"};
constexpr std::array<const char*, 4> kActuators{"theta1_servo", "theta2_servo", "d3_servo",
                                                "theta4_servo"};
constexpr int kLinearAxis = 2;  // d3

// MuJoCo units (rad, m) <-> the controller's (rad, mm).
JointVector to_mujoco(JointVector q) {
  q[kLinearAxis] = mm_to_m(q[kLinearAxis]);
  return q;
}
JointVector from_mujoco(JointVector q) {
  q[kLinearAxis] = m_to_mm(q[kLinearAxis]);
  return q;
}

// Quintic blend 10s³ − 15s⁴ + 6s⁵: zero velocity and acceleration at s = 0 and s = 1.
double quintic(double s) {
  s = std::clamp(s, 0.0, 1.0);
  return s * s * s * (10.0 + s * (-15.0 + 6.0 * s));
}

// The cubic Hermite spline through points p (one every step_s), Catmull-Rom tangents, zero at the
// ends; held at the ends outside [0, (n − 1) step_s].
JointVector hermite_path(const std::vector<JointVector>& p, double step_s, double t_s) {
  const int n = static_cast<int>(p.size());
  if (n == 1 || t_s <= 0.0) return p.front();
  if (t_s >= (n - 1) * step_s) return p.back();
  const int k = std::min(n - 2, static_cast<int>(std::floor(t_s / step_s)));
  const double s = t_s / step_s - k;
  // Tangents per unit s (one step): (p[k+1] − p[k−1]) / 2.
  const JointVector m0 = k == 0 ? JointVector::Zero() : JointVector(0.5 * (p[k + 1] - p[k - 1]));
  const JointVector m1 =
      k + 1 == n - 1 ? JointVector::Zero() : JointVector(0.5 * (p[k + 2] - p[k]));
  const double s2 = s * s, s3 = s2 * s;
  return (2 * s3 - 3 * s2 + 1) * p[k] + (s3 - 2 * s2 + s) * m0 + (-2 * s3 + 3 * s2) * p[k + 1] +
         (s3 - s2) * m1;
}

}  // namespace

JointVector quantise_encoders(JointVector q, const ServoOptions& options) {
  const double rad_per_count = 2.0 * M_PI / options.encoder_counts_per_rev;
  for (int i = 0; i < 4; ++i) {
    const double resolution = i == kLinearAxis ? options.encoder_resolution_mm : rad_per_count;
    q[i] = std::round(q[i] / resolution) * resolution;
  }
  return q;
}

JointVector PathRecord::joints_at(double t_s) const {
  if (joints.empty()) throw std::logic_error("PathRecord::joints_at: an empty record");
  const double x = std::clamp(t_s / dt_s, 0.0, static_cast<double>(joints.size() - 1));
  const auto j = std::min(static_cast<std::size_t>(x), joints.size() - 1);
  if (j + 1 >= joints.size()) return joints.back();
  const double f = x - static_cast<double>(j);
  return (1.0 - f) * joints[j] + f * joints[j + 1];
}

void PathRecord::set_state(World& world, double t_s) const {
  if (qpos.empty()) throw std::logic_error("PathRecord::set_state: an empty record");
  const double x = std::clamp(t_s / dt_s, 0.0, static_cast<double>(qpos.size() - 1));
  const auto j = std::min(static_cast<std::size_t>(x), qpos.size() - 1);
  const double f = x - static_cast<double>(j);
  const Eigen::VectorXd q =
      j + 1 >= qpos.size() ? qpos.back() : Eigen::VectorXd((1.0 - f) * qpos[j] + f * qpos[j + 1]);
  mjData* d = world.data();
  for (int i = 0; i < world.model()->nq; ++i) d->qpos[i] = q[i];
  world.forward();
}

SimRobot::SimRobot(World& world, ServoOptions options) : world_(world), options_(options) {
  const mjModel* m = world_.model();
  for (int i = 0; i < 4; ++i) {
    const int joint = mj_name2id(m, mjOBJ_JOINT, kJoints[i]);
    actuator_[i] = mj_name2id(m, mjOBJ_ACTUATOR, kActuators[i]);
    if (joint < 0 || actuator_[i] < 0) {
      throw std::runtime_error(std::string("the robot model lacks joint or actuator for ") +
                               kJoints[i]);
    }
    qpos_index_[i] = m->jnt_qposadr[joint];
    dof_index_[i] = m->jnt_dofadr[joint];
  }
  for (int i = 0; i < 4; ++i) setpoint_[i] = world_.data()->qpos[qpos_index_[i]];
}

JointVector SimRobot::joint_positions() const {
  JointVector q;
  for (int i = 0; i < 4; ++i) q[i] = world_.data()->qpos[qpos_index_[i]];
  return from_mujoco(q);
}

void SimRobot::set_joint_positions(const JointVector& q) {
  const JointVector q_mujoco = to_mujoco(q);
  for (int i = 0; i < 4; ++i) world_.data()->qpos[qpos_index_[i]] = q_mujoco[i];
}

JointVector SimRobot::encoders() const {
  return quantise_encoders(joint_positions(), options_);
}

PathRecord SimRobot::follow(const std::vector<JointVector>& path, double step_s, double tail_s) {
  if (path.empty()) throw std::invalid_argument("SimRobot::follow: an empty path");
  if (!(step_s > 0.0) || !(tail_s >= 0.0) || !std::isfinite(step_s) || !std::isfinite(tail_s))
    throw std::invalid_argument("SimRobot::follow: step and tail times must be finite, step > 0");
  const mjModel* m = world_.model();
  mjData* d = world_.data();
  const double dt = m->opt.timestep;
  std::vector<JointVector> points;
  for (const JointVector& q : path) {
    if (!q.allFinite()) throw std::invalid_argument("SimRobot::follow: a non-finite step");
    points.push_back(to_mujoco(q));
  }
  PathRecord record;
  record.dt_s = dt;
  const auto keep = [&] {
    record.qpos.emplace_back(Eigen::Map<const Eigen::VectorXd>(d->qpos, m->nq));
    record.joints.push_back(joint_positions());
  };
  keep();
  const double end_s = (static_cast<double>(path.size()) - 1.0) * step_s + tail_s;
  const int steps = static_cast<int>(std::ceil(end_s / dt));
  for (int step = 0; step < steps; ++step) {
    // The setpoint of the step from j · dt to (j + 1) · dt is the path's at (j + 1) · dt (as move_to).
    setpoint_ = hermite_path(points, step_s, (step + 1) * dt);
    for (int i = 0; i < 4; ++i) d->ctrl[actuator_[i]] = setpoint_[i] + integral_[i];
    mj_step(m, d);
    for (int i = 0; i < 4; ++i)
      integral_[i] += options_.integral_gain_per_s * (setpoint_[i] - d->qpos[qpos_index_[i]]) * dt;
    keep();
  }
  mj_forward(m, d);
  return record;
}

MoveResult SimRobot::move_to(const JointVector& command) {
  if (!command.allFinite()) throw std::invalid_argument("SimRobot::move_to: non-finite command");
  const mjModel* m = world_.model();
  mjData* d = world_.data();
  std::string key;
  if (memo_) {
    memo_->of_model(world_.revision());
    key = MoveMemo::key(world_, command, setpoint_, integral_, options_);
    if (const MoveMemo::After* kept = memo_->find(key)) {
      MoveMemo::restore(m, d, kept->physics);
      setpoint_ = kept->setpoint;
      integral_ = kept->integral;
      return kept->result;
    }
  }
  const double dt = m->opt.timestep;
  const JointVector start = setpoint_;
  const JointVector goal = to_mujoco(command);

  double move_s = options_.min_move_s;
  for (int i = 0; i < 4; ++i) {
    const double speed = i == kLinearAxis ? mm_to_m(options_.speed_mm_s) : options_.speed_rad_s;
    move_s = std::max(move_s, std::abs(goal[i] - start[i]) / speed);
  }
  const int ramp_steps = static_cast<int>(std::ceil(move_s / dt));
  const int max_steps = ramp_steps + static_cast<int>(std::ceil(options_.max_settle_s / dt));
  const int hold_steps = std::max(1, static_cast<int>(std::ceil(options_.hold_s / dt)));

  MoveResult result;
  int steady = 0;
  int step = 0;
  for (; step < max_steps && steady < hold_steps; ++step) {
    setpoint_ = start + (goal - start) * quintic(static_cast<double>(step + 1) / ramp_steps);
    for (int i = 0; i < 4; ++i) d->ctrl[actuator_[i]] = setpoint_[i] + integral_[i];
    mj_step(m, d);
    bool within = step + 1 >= ramp_steps;
    for (int i = 0; i < 4; ++i) {
      const double error = setpoint_[i] - d->qpos[qpos_index_[i]];
      integral_[i] += options_.integral_gain_per_s * error * dt;
      const bool linear = i == kLinearAxis;
      const double pos_tol = linear ? mm_to_m(options_.position_tol_mm) : options_.position_tol_rad;
      const double vel_tol =
          linear ? mm_to_m(options_.velocity_tol_mm_s) : options_.velocity_tol_rad_s;
      within = within && std::abs(error) <= pos_tol && std::abs(d->qvel[dof_index_[i]]) <= vel_tol;
    }
    steady = within ? steady + 1 : 0;
  }
  // The data's computed quantities of the state the move left (mj_step's are of the step before).
  mj_forward(m, d);
  result.settled = steady >= hold_steps;
  result.sim_time_s = step * dt;
  result.encoders = encoders();
  result.residual = joint_positions() - command;
  if (memo_) {
    memo_->insert(std::move(key), {MoveMemo::physics_state(m, d), setpoint_, integral_, result});
  }
  return result;
}

}  // namespace sm7::sim
