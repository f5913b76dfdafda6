// The MuJoCo model realises the corrected equation (1): MuJoCo's position of P equals
// controller::forward_kinematics, and the model's joint limits are the controller's.
#include <gtest/gtest.h>

#include <cmath>

#include "controller/sm7_kinematics.hpp"
#include "core/random.hpp"
#include "sim/units.hpp"
#include "sim/world.hpp"

namespace sm7 {
namespace {

sim::SceneSpec minimal_scene() {
  sim::SceneSpec s;
  s.cameras.push_back({"a", {2600.0, 0.0, 800.0}, {450.0, 0.0, 200.0}, 18.0, 64, 48, {}, {}});
  s.cameras.push_back({"b", {2300.0, 900.0, 700.0}, {450.0, 0.0, 200.0}, 18.0, 64, 48, {}, {}});
  return s;
}

TEST(KinematicsMatchesMujoco, ToolPointOverRandomJointSets) {
  sim::World world(minimal_scene());
  const mjModel* m = world.model();
  mjData* d = world.data();
  const auto limits = controller::sm7_joint_limits();
  CounterRng rng(2024);
  const auto u = [&rng](double a, double b) { return a + (b - a) * rng.uniform(); };
  const int qpos[4] = {m->jnt_qposadr[mj_name2id(m, mjOBJ_JOINT, "theta1")],
                       m->jnt_qposadr[mj_name2id(m, mjOBJ_JOINT, "theta2")],
                       m->jnt_qposadr[mj_name2id(m, mjOBJ_JOINT, "d3")],
                       m->jnt_qposadr[mj_name2id(m, mjOBJ_JOINT, "theta4")]};
  double worst = 0.0;
  for (int i = 0; i < 2000; ++i) {
    const controller::JointSet q{u(limits.theta1_min_rad, limits.theta1_max_rad),
                                 u(limits.theta2_min_rad, limits.theta2_max_rad),
                                 u(limits.d3_min_mm, limits.d3_max_mm),
                                 u(limits.theta4_min_rad, limits.theta4_max_rad)};
    // Kinematics only: the joint positions are written directly (mj_kinematics computes poses and
    // nothing else). How the robot gets there through physics is tested in tests/sim.
    d->qpos[qpos[0]] = q.theta1_rad;
    d->qpos[qpos[1]] = q.theta2_rad;
    d->qpos[qpos[2]] = sim::mm_to_m(q.d3_mm);
    d->qpos[qpos[3]] = q.theta4_rad;
    mj_kinematics(m, d);
    const double error = (world.tool_point_mm() - controller::forward_kinematics(q)).norm();
    worst = std::max(worst, error);
    // 1e-6 mm: the project's bound; double precision over 1 m chains of rotations gives ~1e-13 m.
    ASSERT_LE(error, 1e-6) << "at theta1 " << q.theta1_rad << " theta2 " << q.theta2_rad << " d3 "
                           << q.d3_mm << " theta4 " << q.theta4_rad;
  }
  std::cout << "worst |P_mujoco - P_(1)| over 2000 joint sets: " << worst << " mm\n";
}

TEST(KinematicsMatchesMujoco, JointLimitsAgree) {
  sim::World world(minimal_scene());
  const mjModel* m = world.model();
  const auto lim = controller::sm7_joint_limits();
  auto range = [&](const char* joint) {
    const int j = mj_name2id(m, mjOBJ_JOINT, joint);
    EXPECT_TRUE(m->jnt_limited[j]) << joint;
    return std::pair<double, double>(m->jnt_range[2 * j], m->jnt_range[2 * j + 1]);
  };
  EXPECT_NEAR(range("theta1").first, lim.theta1_min_rad, 1e-12);
  EXPECT_NEAR(range("theta1").second, lim.theta1_max_rad, 1e-12);
  EXPECT_NEAR(range("theta2").first, lim.theta2_min_rad, 1e-12);
  EXPECT_NEAR(range("theta2").second, lim.theta2_max_rad, 1e-12);
  EXPECT_NEAR(sim::m_to_mm(range("d3").first), lim.d3_min_mm, 1e-9);
  EXPECT_NEAR(sim::m_to_mm(range("d3").second), lim.d3_max_mm, 1e-9);
  EXPECT_NEAR(range("theta4").first, lim.theta4_min_rad, 1e-12);
  EXPECT_NEAR(range("theta4").second, lim.theta4_max_rad, 1e-12);
}

TEST(KinematicsMatchesMujoco, ModelLoadsWithoutWarnings) {
  sim::take_mujoco_warnings();
  sim::World world(minimal_scene());
  mj_step(world.model(), world.data());
  EXPECT_TRUE(sim::take_mujoco_warnings().empty());
  for (int w = 0; w < mjNWARNING; ++w)
    EXPECT_EQ(world.data()->warning[w].number, 0) << "warning " << w;
}

TEST(KinematicsMatchesMujoco, NothingInTheCellMakesContact) {
  // models/sm7.xml disables MuJoCo's contact pipeline; that is only right while no geom can collide.
  sim::World world(minimal_scene());
  const mjModel* m = world.model();
  EXPECT_TRUE(m->opt.disableflags & mjDSBL_CONTACT);
  for (int g = 0; g < m->ngeom; ++g) {
    EXPECT_EQ(m->geom_contype[g], 0) << mj_id2name(m, mjOBJ_GEOM, g);
    EXPECT_EQ(m->geom_conaffinity[g], 0) << mj_id2name(m, mjOBJ_GEOM, g);
  }
}

}  // namespace
}  // namespace sm7
