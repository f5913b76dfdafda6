// The renderer's depth image against geometry: on the tool tag's face (a plane whose pose the model
// gives) every pixel's depth is the Z, in the camera frame, of the point where that pixel's ray meets
// the plane; where nothing is drawn the depth is 0.
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include "sim/camera_geometry.hpp"
#include "sim/renderer.hpp"
#include "sim/robot.hpp"
#include "sim/tag_geometry.hpp"
#include "support_sim_fixture.hpp"

namespace sm7::sim {
namespace {

using testing::NoMujocoWarnings;

class Depth : public NoMujocoWarnings {};

TEST_F(Depth, TagFacePixelsLieOnThePlaneOfTheTag) {
  World world(testing::two_camera_scene());
  SimRobot robot(world);
  robot.move_to({-0.05, -1.05, 140.0, 1.1});  // the tag faces the cameras
  world.forward();
  Renderer renderer(world);
  const int tool_tag = world.geom_id(kToolTagGeom);
  const TagPose tag = tag_pose(world, kToolTagGeom);
  for (int c = 0; c < world.camera_count(); ++c) {
    const CameraGeometry g = camera_geometry(world, c);
    const std::vector<int> ids = renderer.render_geom_ids(c);
    const std::vector<double> depth = renderer.render_depth_mm(c);
    ASSERT_EQ(depth.size(), ids.size());
    // The face's plane in the camera frame: n . p = n . centre.
    const Eigen::Vector3d n = g.R_CW * tag.normal, p0 = g.to_camera(tag.centre_mm);
    const Eigen::Matrix3d K_inv = g.K().inverse();
    int checked = 0;
    double worst = 0.0;
    for (int y = 1; y + 1 < g.height_px; ++y) {
      for (int x = 1; x + 1 < g.width_px; ++x) {
        const auto at = [&](int u, int v) {
          return ids[static_cast<std::size_t>(v) * g.width_px + u];
        };
        // Inner face pixels only: the box's 3 mm sides can be drawn at the silhouette's edge.
        if (at(x, y) != tool_tag || at(x - 1, y) != tool_tag || at(x + 1, y) != tool_tag ||
            at(x, y - 1) != tool_tag || at(x, y + 1) != tool_tag)
          continue;
        const Eigen::Vector3d ray = K_inv * Eigen::Vector3d(x, y, 1.0);  // z = 1
        const double z = n.dot(p0) / n.dot(ray);
        worst = std::max(worst, std::abs(depth[static_cast<std::size_t>(y) * g.width_px + x] - z));
        ++checked;
      }
    }
    EXPECT_GT(checked, 500) << g.name;
    // 24-bit depth buffer at about 2 m: steps of hundredths of a millimetre.
    EXPECT_LT(worst, 0.5) << g.name << ": worst depth error on the tag face (mm)";
    long empty_with_depth = 0, drawn_without_depth = 0;
    for (std::size_t i = 0; i < ids.size(); ++i) {
      empty_with_depth += ids[i] < 0 && depth[i] != 0.0 ? 1 : 0;
      drawn_without_depth += ids[i] >= 0 && !(depth[i] > 0.0) ? 1 : 0;
    }
    EXPECT_EQ(empty_with_depth, 0) << g.name;
    EXPECT_EQ(drawn_without_depth, 0) << g.name;
  }
}

}  // namespace
}  // namespace sm7::sim
