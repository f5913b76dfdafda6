// The simulated SM7 reaches and holds commanded joint sets through its physics (position servos with
// integral action), never by writing qpos.
#include <gtest/gtest.h>

#include <cmath>

#include "core/random.hpp"
#include "sim/robot.hpp"
#include "support_sim_fixture.hpp"

namespace sm7::sim {
namespace {

using testing::NoMujocoWarnings;

// Joint ranges sampled: the model's limits, 5° / 5 mm inside them so moves never end on a stop.
JointVector random_joints(CounterRng& rng) {
  const auto u = [&rng](double a, double b) { return a + (b - a) * rng.uniform(); };
  return {u(-105.0, 105.0) * M_PI / 180.0, u(-140.0, 140.0) * M_PI / 180.0, u(5.0, 195.0),
          u(-180.0, 180.0) * M_PI / 180.0};
}

class RobotServo : public NoMujocoWarnings {};

TEST_F(RobotServo, ReachesAndHoldsCommandedJointSets) {
  World world(testing::two_camera_scene());
  SimRobot robot(world);
  const ServoOptions& o = robot.options();
  CounterRng rng(7);
  for (int trial = 0; trial < 12; ++trial) {
    const JointVector command = random_joints(rng);
    const MoveResult move = robot.move_to(command);
    ASSERT_TRUE(move.settled) << "trial " << trial << " residual " << move.residual.transpose();
    // Settling means within the stated tolerance of the command (see ServoOptions).
    for (int i : {0, 1, 3})
      EXPECT_LE(std::abs(move.residual[i]), o.position_tol_rad) << "joint " << i;
    EXPECT_LE(std::abs(move.residual[2]), o.position_tol_mm);
    // Encoders read the settled joints to within half a count.
    const double half_count = M_PI / o.encoder_counts_per_rev;
    const JointVector truth = robot.joint_positions();
    for (int i : {0, 1, 3}) EXPECT_LE(std::abs(move.encoders[i] - truth[i]), half_count + 1e-15);
    EXPECT_LE(std::abs(move.encoders[2] - truth[2]), 0.5 * o.encoder_resolution_mm + 1e-12);

    // Held: another second of physics under the same command stays within the tolerance.
    const MoveResult hold = robot.move_to(command);
    EXPECT_TRUE(hold.settled);
    for (int i : {0, 1, 3}) EXPECT_LE(std::abs(hold.residual[i]), o.position_tol_rad);
    EXPECT_LE(std::abs(hold.residual[2]), o.position_tol_mm);
  }
}

TEST_F(RobotServo, GravityDroopIsRemovedByIntegralAction) {
  // With the integral action off, the vertical axis sags by m g / kp under gravity; with it on the
  // droop goes. m g / kp = (1.5 + 0.4) kg * 9.81 / 40000 N/m = 0.466 mm (models/sm7.xml).
  ServoOptions proportional_only;
  proportional_only.integral_gain_per_s = 0.0;
  proportional_only.max_settle_s = 2.0;
  World world(testing::two_camera_scene());
  SimRobot robot(world, proportional_only);
  const MoveResult move = robot.move_to({0.3, -0.8, 100.0, 0.5});
  EXPECT_NEAR(move.residual[2], 1.9 * 9.81 / 40000.0 * 1000.0,
              0.02);  // mm; 0.02: armature, damping

  World world2(testing::two_camera_scene());
  SimRobot robot2(world2);
  const MoveResult move2 = robot2.move_to({0.3, -0.8, 100.0, 0.5});
  ASSERT_TRUE(move2.settled);
  EXPECT_LE(std::abs(move2.residual[2]), robot2.options().position_tol_mm);
}

TEST_F(RobotServo, RejectsNonFiniteCommands) {
  World world(testing::two_camera_scene());
  SimRobot robot(world);
  EXPECT_THROW(robot.move_to({NAN, 0.0, 0.0, 0.0}), std::invalid_argument);
}

}  // namespace
}  // namespace sm7::sim
