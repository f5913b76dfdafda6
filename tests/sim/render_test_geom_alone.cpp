// Renderer::render_geom_alone: the tag's whole silhouette whatever covers it. It holds the tag and
// nothing else, every pixel where the full scene shows the tag, and the same pixels with a screen
// in front of the tag as without; drawing it leaves the other renders as they were.
#include <gtest/gtest.h>

#include <algorithm>
#include <stdexcept>

#include <Eigen/Geometry>

#include "sim/camera_geometry.hpp"
#include "sim/renderer.hpp"
#include "sim/robot.hpp"
#include "sim/tag_geometry.hpp"
#include "support_sim_fixture.hpp"

namespace sm7::sim {
namespace {

using testing::NoMujocoWarnings;

class GeomAlone : public NoMujocoWarnings {};

long count_of(const std::vector<int>& ids, int geom) {
  return static_cast<long>(std::count(ids.begin(), ids.end(), geom));
}

TEST_F(GeomAlone, TheTagsWholeSilhouetteWhateverCoversIt) {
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
  const int tag = world.geom_id(kToolTagGeom);

  std::vector<std::vector<int>> alone, full;
  for (int c = 0; c < world.camera_count(); ++c) {
    full.push_back(renderer.render_geom_ids(c));
    alone.push_back(renderer.render_geom_alone(c, tag));
    EXPECT_EQ(renderer.render_geom_ids(c), full[c]) << "render_geom_ids after render_geom_alone";
    EXPECT_GT(count_of(alone[c], tag), 500);
    EXPECT_EQ(count_of(alone[c], tag) + count_of(alone[c], -1), static_cast<long>(alone[c].size()));
    for (std::size_t i = 0; i < full[c].size(); ++i)
      if (full[c][i] == tag) ASSERT_EQ(alone[c][i], tag) << "pixel " << i;
  }

  // A screen 400 mm in front of the tag on camera 0's line of sight hides it there; the tag's
  // silhouette stays the same, pixel for pixel.
  const CameraGeometry g0 = camera_geometry(world, 0);
  const Eigen::Vector3d centre = tag_pose(world, kToolTagGeom).centre_mm;
  const Eigen::Vector3d towards = (g0.p_WC_mm - centre).normalized();
  Eigen::Matrix3d R;  // the screen's thin x axis along the line of sight
  R.col(0) = towards;
  R.col(1) = Eigen::Vector3d::UnitZ().cross(towards).normalized();
  R.col(2) = R.col(0).cross(R.col(1));
  world.place_mocap("screen", centre + 400.0 * towards, R);
  world.forward();
  EXPECT_EQ(count_of(renderer.render_geom_ids(0), tag), 0);
  for (int c = 0; c < world.camera_count(); ++c)
    EXPECT_EQ(renderer.render_geom_alone(c, tag), alone[c]) << "camera " << c;

  EXPECT_THROW(renderer.render_geom_alone(0, world.model()->ngeom), std::out_of_range);
  EXPECT_THROW(renderer.render_geom_alone(0, -1), std::out_of_range);
}

}  // namespace
}  // namespace sm7::sim
