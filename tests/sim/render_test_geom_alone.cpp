// Renderer::render_geom_alone: the tag's whole silhouette whatever covers it. It holds the tag and
// nothing else, every pixel where the full scene shows the tag, and the same pixels with a screen
// in front of the tag as without; drawing it leaves the other renders as they were. Where the
// robot's own tool covers the tag, the ray casts of keypoint visibility agree that it is hidden.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <utility>

#include <Eigen/Geometry>

#include "sim/camera_geometry.hpp"
#include "sim/renderer.hpp"
#include "sim/robot.hpp"
#include "sim/scene_builder.hpp"
#include "sim/tag_geometry.hpp"
#include "sim/visibility.hpp"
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
    for (std::size_t i = 0; i < full[c].size(); ++i) {
      if (full[c][i] == tag) {
        ASSERT_EQ(alone[c][i], tag) << "pixel " << i;
      }
    }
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

TEST_F(GeomAlone, WhereTheRobotCoversTheTagRayCastsSayHidden) {
  // A camera high above the tool looks down past its flange and quill onto the plate's top edge.
  SceneSpec spec;
  spec.cameras.push_back(
      {"high", {1600.0, -50.0, 1800.0}, {450.0, -50.0, 150.0}, 20.0, 640, 480, {}, {}});
  spec.cameras.push_back(
      {"level", {2600.0, -50.0, 400.0}, {450.0, -50.0, 150.0}, 20.0, 640, 480, {}, {}});
  World world(spec);
  SimRobot robot(world);
  const double deg = M_PI / 180.0;  // theta1 + theta2 + theta4 = 0: the tag faces +x
  robot.move_to({20.0 * deg, -60.0 * deg, 60.0, 40.0 * deg});
  world.forward();
  Renderer renderer(world);
  const int tag = world.geom_id(kToolTagGeom);
  const TagPose pose = tag_pose(world, kToolTagGeom);
  const Eigen::Vector3d right = (pose.corners_mm[1] - pose.corners_mm[0]).normalized();
  const Eigen::Vector3d up = (pose.corners_mm[2] - pose.corners_mm[1]).normalized();
  const CameraGeometry g = camera_geometry(world, 0);
  const Eigen::Matrix3d K_inv = g.K().inverse();
  const std::vector<int> alone = renderer.render_geom_alone(0, tag);
  const std::vector<int> full = renderer.render_geom_ids(0);
  const auto at = [&](const std::vector<int>& ids, int x, int y) {
    return ids[static_cast<std::size_t>(y) * g.width_px + x];
  };
  // A pixel well inside a region (its four neighbours alike) whose centre's ray meets the face at
  // least 1 mm inside its edges: the ray cast to that point sees what the render drew there.
  long hidden = 0, seen = 0;
  for (int y = 1; y + 1 < g.height_px; ++y) {
    for (int x = 1; x + 1 < g.width_px; ++x) {
      if (at(alone, x, y) != tag) continue;
      const bool covered = at(full, x, y) != tag;
      bool interior = true;
      for (const auto& [dx, dy] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}})
        interior = interior && at(alone, x + dx, y + dy) == tag &&
                   (at(full, x + dx, y + dy) != tag) == covered;
      if (!interior) continue;
      const Eigen::Vector3d ray = g.R_CW.transpose() * (K_inv * Eigen::Vector3d(x, y, 1.0));
      const double t = (pose.centre_mm - g.p_WC_mm).dot(pose.normal) / ray.dot(pose.normal);
      const Eigen::Vector3d p = g.p_WC_mm + t * ray, local = p - pose.centre_mm;
      const double half = kTagFaceHalfMm - 1.0;
      if (std::abs(local.dot(right)) > half || std::abs(local.dot(up)) > half) continue;
      if (covered) {
        ++hidden;
        EXPECT_GE(at(full, x, y), 0);
        EXPECT_FALSE(point_visible(world, 0, p, pose.body)) << x << ", " << y;
      } else {
        ++seen;
        EXPECT_TRUE(point_visible(world, 0, p, pose.body)) << x << ", " << y;
      }
    }
  }
  std::printf("[geom alone] robot-covered interior pixels %ld, seen %ld\n", hidden, seen);
  // Enough pixels of each kind for the checks above to mean something (measured 2026-12-21: 62
  // covered by the robot, 1343 seen).
  EXPECT_GT(hidden, 20);
  EXPECT_GT(seen, 500);
}

}  // namespace
}  // namespace sm7::sim
