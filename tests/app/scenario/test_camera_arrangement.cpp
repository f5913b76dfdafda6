// The camera arrangement of a sweep's cameras.count and cameras.distance_mm, against trigonometry
// done independently here (a rotation of the +x axis about y by the elevation, then about z by the
// azimuth) and the default scene's three cameras.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "app/scenario/camera_arrangement.hpp"
#include "app/scenario/scenario.hpp"
#include "support_cli.hpp"

namespace sm7::app {
namespace {

constexpr double kPi = 3.14159265358979323846;

Eigen::Vector3d expected_position(const Eigen::Vector3d& look_at, double d, double az_deg,
                                  double el_deg) {
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(az_deg * kPi / 180, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(-el_deg * kPi / 180, Eigen::Vector3d::UnitY()))
                                .toRotationMatrix();
  return look_at + d * (R * Eigen::Vector3d::UnitX());
}

TEST(CameraArrangement, ThreeCamerasAreTheDefaultScenesDirections) {
  const Eigen::Vector3d look_at(450, -50, 200);
  const auto cams = arrange_cameras(3, 2000.0, look_at, 18.0, 2000.0);
  ASSERT_EQ(cams.size(), 3u);
  const double az[] = {25, 0, -25}, el[] = {15, 20, 10};
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(cams[i].azimuth_deg, az[i], 1e-12);
    EXPECT_NEAR(cams[i].elevation_deg, el[i], 1e-12);
    EXPECT_LT((cams[i].position_mm - expected_position(look_at, 2000.0, az[i], el[i])).norm(),
              1e-9);
    EXPECT_NEAR(cams[i].fovy_deg, 18.0, 1e-12);  // the reference distance: the reference fovy
  }
  // The default scene's files: same directions from the look-at point (to their 0.1 mm rounding).
  const Scenario s = load_scenario(testing::kPaperScene);
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d dir = (s.cameras[i].position_mm - s.cameras[i].look_at_mm).normalized();
    EXPECT_LT((dir - (cams[i].position_mm - look_at).normalized()).norm(), 1e-4) << i;
  }
}

TEST(CameraArrangement, FiveCamerasInterpolateAndKeepTheField) {
  const Eigen::Vector3d look_at(400, 0, 100);
  const double d = 3500.0, ref_fovy = 18.0, ref_d = 2394.0;
  const auto cams = arrange_cameras(5, d, look_at, ref_fovy, ref_d);
  ASSERT_EQ(cams.size(), 5u);
  const double az[] = {25, 12.5, 0, -12.5, -25}, el[] = {15, 17.5, 20, 15, 10};
  for (int i = 0; i < 5; ++i) {
    EXPECT_NEAR(cams[i].azimuth_deg, az[i], 1e-12);
    EXPECT_NEAR(cams[i].elevation_deg, el[i], 1e-12);
    EXPECT_NEAR((cams[i].position_mm - look_at).norm(), d, 1e-9);
    EXPECT_LT((cams[i].position_mm - expected_position(look_at, d, az[i], el[i])).norm(), 1e-9);
    // The half-height of the view at the look-at point is the reference camera's.
    EXPECT_NEAR(d * std::tan(cams[i].fovy_deg * kPi / 360), ref_d * std::tan(ref_fovy * kPi / 360),
                1e-9);
  }
}

TEST(CameraArrangement, TwoCamerasAtTheEndsOfTheSpan) {
  const auto cams = arrange_cameras(2, 1500.0, Eigen::Vector3d::Zero(), 18.0, 2000.0);
  ASSERT_EQ(cams.size(), 2u);
  EXPECT_NEAR(cams[0].azimuth_deg, 25.0, 1e-12);
  EXPECT_NEAR(cams[1].azimuth_deg, -25.0, 1e-12);
  EXPECT_THROW(arrange_cameras(1, 1500.0, Eigen::Vector3d::Zero(), 18.0, 2000.0),
               std::invalid_argument);
  EXPECT_THROW(arrange_cameras(3, 0.0, Eigen::Vector3d::Zero(), 18.0, 2000.0),
               std::invalid_argument);
}

}  // namespace
}  // namespace sm7::app
