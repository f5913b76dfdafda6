// Trajectory generation: 21 joint-space steps from a start to an approach point, limits, statuses.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>

#include "controller/trajectory.hpp"
#include "support_synthetic_rig.hpp"

namespace sm7::controller {
namespace {

const Eigen::Vector3d kStartMm(350.0, 100.0, 250.0);
const Eigen::Vector3d kApproachMm = testing::kTargetMm + Eigen::Vector3d(-15.0, 20.0, 25.0);

TEST(Trajectory, TwentyOneStepsFromStartToApproach) {
  const JointSet start = testing::ik_or_die(kStartMm, 0.4);
  const Trajectory t = make_trajectory(start, kApproachMm);
  ASSERT_TRUE(t.ok()) << t.message;
  ASSERT_EQ(t.steps.size(), 21u);
  // Endpoints: the start exactly, the approach point to IK rounding (1e-9 mm).
  EXPECT_EQ(t.steps.front().theta1_rad, start.theta1_rad);
  EXPECT_EQ(t.steps.front().d3_mm, start.d3_mm);
  EXPECT_LT((forward_kinematics(t.steps.back()) - kApproachMm).norm(), 1e-9);
  for (const JointSet& q : t.steps) {
    EXPECT_TRUE(sm7_joint_limits().contains(q));
    EXPECT_NEAR(tool_yaw_of(q), 0.4, 1e-12);  // the tag keeps facing the same way
    EXPECT_EQ(elbow_of(q), elbow_of(start));
  }
}

TEST(Trajectory, SamplesAreNotCollinear) {
  // The fit (4), (5) needs F's spanning at least a plane: the path's F's must not lie on a line.
  const Trajectory t = make_trajectory(testing::ik_or_die(kStartMm), kApproachMm);
  ASSERT_TRUE(t.ok());
  Eigen::MatrixXd D(3, static_cast<Eigen::Index>(t.steps.size()));
  const Eigen::Vector3d F0 = forward_kinematics(t.steps.front());
  for (size_t i = 0; i < t.steps.size(); ++i) {
    D.col(static_cast<Eigen::Index>(i)) = forward_kinematics(t.steps[i]) - F0;
  }
  const Eigen::Vector3d sv = Eigen::JacobiSVD<Eigen::MatrixXd>(D).singularValues();
  EXPECT_GT(sv(1), 1.0);  // mm: a real spread off the chord, not rounding
  EXPECT_GT(sv(2), 1.0);  // and off the plane, so the target depth is observed too
}

TEST(Trajectory, StepCountIsAnOption) {
  TrajectoryOptions o;
  o.steps = 5;
  const Trajectory t = make_trajectory(testing::ik_or_die(kStartMm), kApproachMm, o);
  ASSERT_TRUE(t.ok());
  EXPECT_EQ(t.steps.size(), 5u);
  o.steps = 1;
  EXPECT_EQ(make_trajectory(testing::ik_or_die(kStartMm), kApproachMm, o).status,
            TrajectoryStatus::kTooFewSteps);
}

TEST(Trajectory, UnreachableApproach) {
  const Trajectory t = make_trajectory(testing::ik_or_die(kStartMm), {700.0, 0.0, 200.0});
  EXPECT_EQ(t.status, TrajectoryStatus::kApproachUnreachable);
  EXPECT_TRUE(t.steps.empty());
  EXPECT_FALSE(t.message.empty());
}

TEST(Trajectory, NonFinite) {
  EXPECT_EQ(make_trajectory(testing::ik_or_die(kStartMm), {NAN, 0.0, 200.0}).status,
            TrajectoryStatus::kNonFiniteInput);
}

TEST(Trajectory, ExplicitJointSetsReportTheStepOutsideTheLimits) {
  std::vector<JointSet> steps(21, JointSet{0.1, 0.5, 100.0, 0.0});
  EXPECT_TRUE(from_joint_sets(steps).ok());
  steps[13].d3_mm = 201.0;
  const Trajectory t = from_joint_sets(steps);
  EXPECT_EQ(t.status, TrajectoryStatus::kOutsideLimits);
  EXPECT_EQ(t.bad_step, 13);
  EXPECT_NE(t.message.find("step 13"), std::string::npos) << t.message;
}

TEST(Trajectory, InterpolationBetweenInLimitEndsStaysInLimits) {
  const JointSet a{-1.9, -2.5, 0.0, -6.0}, b{1.9, 2.5, 200.0, 6.0};
  const Trajectory t = interpolate_joints(a, b, 21);
  ASSERT_TRUE(t.ok());
  EXPECT_NEAR(t.steps[10].theta1_rad, 0.0, 1e-12);
  EXPECT_NEAR(t.steps[10].d3_mm, 100.0, 1e-12);
  EXPECT_EQ(t.steps.back().theta4_rad, 6.0);
  const Trajectory bad = interpolate_joints(a, JointSet{2.0, 0.0, 0.0, 0.0}, 21);  // θ1 > 110°
  EXPECT_EQ(bad.status, TrajectoryStatus::kOutsideLimits);
  EXPECT_EQ(bad.bad_step, 20);
}

}  // namespace
}  // namespace sm7::controller
