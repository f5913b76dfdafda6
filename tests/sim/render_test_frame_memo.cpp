// The renderer's kept frames (sim/frame_memo.hpp) against a renderer that keeps none: over robot
// poses, obstacles and cameras, every frame a keeping renderer returns, drawn or found, equals the
// other renderer's new render pixel for pixel; a state seen again is found (counted), a state that
// differs in anything drawn is drawn; new textures in the world forget the frames; a full memo
// stores no more.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <vector>

#include "sim/procedural_texture.hpp"
#include "sim/renderer.hpp"
#include "sim/robot.hpp"
#include "sim/world.hpp"
#include "support_sim_fixture.hpp"

namespace sm7::sim {
namespace {

using testing::NoMujocoWarnings;

SceneSpec scene_with_obstacle() {
  SceneSpec s = testing::two_camera_scene();
  s.obstacles.push_back({"ob0", ObstacleShape::kBox, {60.0, 40.0, 80.0}, 0.25, false});
  return s;
}

const std::vector<JointVector> kPoses = {
    {0.0, -1.0, 120.0, 0.5}, {0.3, -1.2, 90.0, 1.1}, {-0.25, -0.8, 150.0, -0.4}};

class FrameMemoRender : public NoMujocoWarnings {};

TEST_F(FrameMemoRender, KeptFramesAreNewRendersAndStatesSeenAgainAreFound) {
  World world(scene_with_obstacle());
  Renderer keeping(world), plain(world);
  keeping.keep_frames(std::size_t{64} << 20);
  const int cameras = world.camera_count();
  std::vector<std::vector<std::uint8_t>> first;  // per pose and camera
  for (int round = 0; round < 2; ++round) {
    for (std::size_t k = 0; k < kPoses.size(); ++k) {
      world.reset();
      SimRobot robot(world);
      robot.move_to(kPoses[k]);
      world.forward();
      for (int c = 0; c < cameras; ++c) {
        const long long hits = keeping.frame_memo()->hits();
        const GrayImage kept = keeping.render(c);
        const GrayImage drawn = plain.render(c);
        ASSERT_EQ(kept.pixels, drawn.pixels)
            << "round " << round << " pose " << k << " camera " << c;
        // The first round draws every frame; the second finds every one.
        EXPECT_EQ(keeping.frame_memo()->hits() - hits, round) << "pose " << k << " camera " << c;
        if (round == 0) first.push_back(kept.pixels);
      }
    }
  }
  // The poses' frames differ from each other (the test would prove nothing otherwise).
  EXPECT_NE(first[0], first[static_cast<std::size_t>(cameras)]);
}

TEST_F(FrameMemoRender, AnythingDrawnThatChangesIsDrawnAgain) {
  World world(scene_with_obstacle());
  Renderer keeping(world), plain(world);
  keeping.keep_frames(std::size_t{64} << 20);
  SimRobot robot(world);
  robot.move_to(kPoses[0]);
  world.forward();
  const GrayImage before = keeping.render(0);
  // An obstacle in view of camera 0, then a camera moved: each a new frame, equal to a new render.
  world.place_mocap("ob0", world.tool_point_mm() + Eigen::Vector3d(300.0, 40.0, 0.0));
  world.forward();
  const GrayImage with_obstacle = keeping.render(0);
  EXPECT_NE(with_obstacle.pixels, before.pixels);
  EXPECT_EQ(with_obstacle.pixels, plain.render(0).pixels);
  CameraPose pose = world.nominal_camera_pose(0);
  pose.p_WC_mm.x() += 5.0;
  world.set_camera_pose(0, pose);
  world.forward();
  const GrayImage moved = keeping.render(0);
  EXPECT_NE(moved.pixels, with_obstacle.pixels);
  EXPECT_EQ(moved.pixels, plain.render(0).pixels);
  EXPECT_EQ(keeping.frame_memo()->hits(), 0);
  EXPECT_EQ(keeping.frame_memo()->misses(), 3);
}

TEST_F(FrameMemoRender, NewTexturesForgetAndAFullMemoStoresNoMore) {
  SceneSpec spec = scene_with_obstacle();
  spec.appearance.floor_texture_png = procedural_texture_png(TextureParams{});
  World world(spec);
  Renderer keeping(world);
  const std::size_t frame_bytes = static_cast<std::size_t>(world.spec().cameras[0].width_px) *
                                  world.spec().cameras[0].height_px;
  // Room for one frame and its key, not two.
  keeping.keep_frames(frame_bytes + frame_bytes / 2);
  keeping.render(0);
  const std::size_t one = keeping.frame_memo()->size_bytes();
  EXPECT_GT(one, frame_bytes);
  keeping.render(1);
  EXPECT_EQ(keeping.frame_memo()->size_bytes(), one);  // full: camera 1's frame was not kept
  keeping.render(0);
  EXPECT_EQ(keeping.frame_memo()->hits(), 1);
  // Another floor texture: the next draw uploads it and forgets the frames drawn with the old one.
  TextureParams stripes;
  stripes.kind = TextureKind::kStripes;
  spec.appearance.floor_texture_png = procedural_texture_png(stripes);
  ASSERT_TRUE(world.update(spec));
  keeping.render(0);
  EXPECT_EQ(keeping.frame_memo()->hits(), 1);          // drawn again
  EXPECT_EQ(keeping.frame_memo()->size_bytes(), one);  // and only the new frame kept
}

}  // namespace
}  // namespace sm7::sim
