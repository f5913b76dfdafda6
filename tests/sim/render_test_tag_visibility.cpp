// The tool tag in the rendered scene: its ground-truth pixels, ray-cast visibility and segmentation
// agree with each other, and an obstacle between a camera and the tag hides it in all three.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "sim/camera_geometry.hpp"
#include "sim/renderer.hpp"
#include "sim/robot.hpp"
#include "sim/tag_geometry.hpp"
#include "sim/visibility.hpp"
#include "support_sim_fixture.hpp"

namespace sm7::sim {
namespace {

using testing::NoMujocoWarnings;

class TagVisibility : public NoMujocoWarnings {};

int geom_at(const std::vector<int>& ids, const CameraGeometry& g, const Eigen::Vector2d& px) {
  const int x = static_cast<int>(std::lround(px.x()));
  const int y = static_cast<int>(std::lround(px.y()));
  return ids[static_cast<std::size_t>(y) * g.width_px + x];
}

TEST_F(TagVisibility, TagSeenUntilAnObstacleComesBetween) {
  SceneSpec spec = testing::two_camera_scene();
  ObstacleSpec screen;
  screen.name = "screen";
  screen.half_size_mm = {5.0, 80.0, 80.0};
  spec.obstacles.push_back(screen);
  World world(spec);
  SimRobot robot(world);
  robot.move_to({-0.05, -1.05, 140.0, 1.1});  // tool yaw 0: the tag faces +x, toward the cameras
  world.forward();
  Renderer renderer(world);
  const int tool_tag = world.geom_id(kToolTagGeom);

  TagPose tag = tag_pose(world, kToolTagGeom);
  // The tag's centre is the model's point P.
  EXPECT_LE((tag.centre_mm - world.tool_point_mm()).norm(), 1e-9);
  for (int c = 0; c < world.camera_count(); ++c) {
    const CameraGeometry g = camera_geometry(world, c);
    const Eigen::Vector2d px = *g.project(tag.centre_mm);
    ASSERT_TRUE(g.in_image(px));
    EXPECT_TRUE(point_visible(world, c, tag.centre_mm, tag.body));
    EXPECT_EQ(geom_at(renderer.render_geom_ids(c), g, px), tool_tag) << g.name;
    for (const auto& corner : tag.corners_mm)
      EXPECT_TRUE(point_visible(world, c, corner, tag.body));
  }

  // A screen 400 mm in front of the tag, square to camera 0's line of sight.
  const CameraGeometry g0 = camera_geometry(world, 0);
  const Eigen::Vector3d towards = (g0.p_WC_mm - tag.centre_mm).normalized();
  Eigen::Matrix3d R;  // the screen's thin x axis along the line of sight
  R.col(0) = towards;
  R.col(1) = Eigen::Vector3d::UnitZ().cross(towards).normalized();
  R.col(2) = R.col(0).cross(R.col(1));
  world.place_mocap("screen", tag.centre_mm + 400.0 * towards, R);
  world.forward();
  tag = tag_pose(world, kToolTagGeom);
  EXPECT_FALSE(point_visible(world, 0, tag.centre_mm, tag.body));
  const Eigen::Vector2d px0 = *g0.project(tag.centre_mm);
  EXPECT_EQ(geom_at(renderer.render_geom_ids(0), g0, px0), world.geom_id("screen"));
  // Camera 1 looks from 27° aside: its line of sight passes 200 mm from the screen centre.
  EXPECT_TRUE(point_visible(world, 1, tag.centre_mm, tag.body));
}

}  // namespace
}  // namespace sm7::sim
