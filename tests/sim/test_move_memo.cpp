// The servo's kept moves (sim/move_memo.hpp) against a robot that keeps none, in a world of its own:
// a trajectory of moves run twice from the reset state; the second time every move is found, and
// after every move the physics state, the bodies' and sites' poses, the encoders and the move's
// result equal the simulated ones byte for byte. A move from another state (a mocap body moved,
// another command) is simulated; a full memo stores no more.
#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "sim/move_memo.hpp"
#include "sim/robot.hpp"
#include "sim/world.hpp"
#include "support_sim_fixture.hpp"

namespace sm7::sim {
namespace {

const std::vector<JointVector> kMoves = {
    {0.0, -1.0, 120.0, 0.5}, {0.3, -1.2, 90.0, 1.1}, {-0.25, -0.8, 150.0, -0.4}, {0.1, -1.1, 100.0, 0.2}};

bool same_doubles(const mjtNum* a, const mjtNum* b, int n) {
  return std::memcmp(a, b, sizeof(mjtNum) * static_cast<std::size_t>(n)) == 0;
}

// Everything a move leaves that the project reads: the physics state and the computed poses.
void expect_same_data(const World& a, const World& b, const char* what) {
  const mjModel* m = a.model();
  EXPECT_EQ(MoveMemo::physics_state(m, a.data()), MoveMemo::physics_state(m, b.data())) << what;
  EXPECT_TRUE(same_doubles(a.data()->xpos, b.data()->xpos, 3 * m->nbody)) << what;
  EXPECT_TRUE(same_doubles(a.data()->xquat, b.data()->xquat, 4 * m->nbody)) << what;
  EXPECT_TRUE(same_doubles(a.data()->site_xpos, b.data()->site_xpos, 3 * m->nsite)) << what;
  EXPECT_TRUE(same_doubles(a.data()->geom_xpos, b.data()->geom_xpos, 3 * m->ngeom)) << what;
}

void expect_same_result(const MoveResult& a, const MoveResult& b) {
  EXPECT_EQ(a.settled, b.settled);
  EXPECT_EQ(a.sim_time_s, b.sim_time_s);
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(a.encoders[i], b.encoders[i]);
    EXPECT_EQ(a.residual[i], b.residual[i]);
  }
}

class MoveMemoTest : public testing::NoMujocoWarnings {};

TEST_F(MoveMemoTest, KeptMovesLeaveWhatSimulatedMovesLeave) {
  World keeping(testing::two_camera_scene()), plain(testing::two_camera_scene());
  MoveMemo memo(std::size_t{1} << 20);
  for (int round = 0; round < 2; ++round) {
    keeping.reset(), plain.reset();
    SimRobot kept_robot(keeping), plain_robot(plain);
    kept_robot.keep_moves(&memo);
    for (std::size_t k = 0; k < kMoves.size(); ++k) {
      const long long hits = memo.hits();
      const MoveResult a = kept_robot.move_to(kMoves[k]);
      const MoveResult b = plain_robot.move_to(kMoves[k]);
      EXPECT_EQ(memo.hits() - hits, round) << "round " << round << " move " << k;
      expect_same_result(a, b);
      expect_same_data(keeping, plain, "after a move");
      for (int i = 0; i < 4; ++i) EXPECT_EQ(kept_robot.encoders()[i], plain_robot.encoders()[i]);
    }
  }
  EXPECT_EQ(memo.hits(), static_cast<long long>(kMoves.size()));
  // The moves' states differ from each other (the test would prove nothing otherwise).
  EXPECT_GT(memo.size_bytes(), 0u);
}

TEST_F(MoveMemoTest, AMoveFromAnotherStateIsSimulated) {
  World keeping(testing::two_camera_scene()), plain(testing::two_camera_scene());
  MoveMemo memo(std::size_t{1} << 20);
  {
    SimRobot robot(keeping);
    robot.keep_moves(&memo);
    robot.move_to(kMoves[0]);
  }
  // The same command from a state whose mocap body (the target marker) stands elsewhere.
  keeping.reset(), plain.reset();
  for (World* w : {&keeping, &plain}) {
    w->place_mocap("target_marker", Eigen::Vector3d(400.0, 100.0, 50.0));
    w->forward();
  }
  SimRobot kept_robot(keeping), plain_robot(plain);
  kept_robot.keep_moves(&memo);
  expect_same_result(kept_robot.move_to(kMoves[0]), plain_robot.move_to(kMoves[0]));
  expect_same_data(keeping, plain, "after the mocap body moved");
  // Another command from a kept state.
  expect_same_result(kept_robot.move_to(kMoves[1]), plain_robot.move_to(kMoves[1]));
  EXPECT_EQ(memo.hits(), 0);
  EXPECT_EQ(memo.misses(), 3);
}

TEST_F(MoveMemoTest, AFullMemoStoresNoMore) {
  World world(testing::two_camera_scene());
  MoveMemo probe(std::size_t{1} << 20);
  {
    SimRobot robot(world);
    robot.keep_moves(&probe);
    robot.move_to(kMoves[0]);
  }
  const std::size_t one = probe.size_bytes();
  ASSERT_GT(one, 0u);
  MoveMemo memo(one + one / 2);  // room for one move
  world.reset();
  SimRobot robot(world);
  robot.keep_moves(&memo);
  robot.move_to(kMoves[0]);
  robot.move_to(kMoves[1]);
  EXPECT_EQ(memo.size_bytes(), one);
}

}  // namespace
}  // namespace sm7::sim
