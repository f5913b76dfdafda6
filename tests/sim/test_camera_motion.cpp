// Cameras that move (sim/camera_motion.hpp, World::set_camera_pose): the pose arithmetic against
// rotations written out by hand, the jitter's draws (deterministic from the seed, with the stated
// standard deviations), and the world's camera poses set, read back through the ground truth
// (sim/camera_geometry), and restored by restore_camera_pose, reset and restore_state.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/seeds.hpp"
#include "sim/camera_geometry.hpp"
#include "sim/camera_motion.hpp"
#include "support_sim_fixture.hpp"

namespace sm7::sim {
namespace {

using testing::NoMujocoWarnings;

constexpr double kExact = 1e-12;  // rotations and mm of O(1000): a few ulps

double rad(double deg) {
  return deg * std::numbers::pi / 180.0;
}
Eigen::Matrix3d rot_x(double deg) {
  const double c = std::cos(rad(deg)), s = std::sin(rad(deg));
  Eigen::Matrix3d r;
  r << 1, 0, 0, 0, c, -s, 0, s, c;
  return r;
}
Eigen::Matrix3d rot_y(double deg) {
  const double c = std::cos(rad(deg)), s = std::sin(rad(deg));
  Eigen::Matrix3d r;
  r << c, 0, s, 0, 1, 0, -s, 0, c;
  return r;
}
Eigen::Matrix3d rot_z(double deg) {
  const double c = std::cos(rad(deg)), s = std::sin(rad(deg));
  Eigen::Matrix3d r;
  r << c, -s, 0, s, c, 0, 0, 0, 1;
  return r;
}

// A camera at (100, -2000, 500) mm looking along world +y with world +z up in its image: C's x is
// world x, C's y is world -z, C's z is world +y.
CameraPose looking_along_y() {
  CameraPose p;
  p.R_CW << 1, 0, 0, 0, 0, -1, 0, 1, 0;
  p.p_WC_mm = {100.0, -2000.0, 500.0};
  return p;
}

TEST(CameraMotion, EulerAnglesAreIntrinsicXyz) {
  const Eigen::Vector3d r(12.0, -31.0, 47.0);
  EXPECT_LE((euler_xyz_deg(r) - rot_x(12.0) * rot_y(-31.0) * rot_z(47.0)).norm(), kExact);
  EXPECT_LE((euler_xyz_deg({0, 0, 0}) - Eigen::Matrix3d::Identity()).norm(), kExact);
}

TEST(CameraMotion, TranslationIsAlongTheCamerasOwnAxes) {
  const CameraPose nominal = looking_along_y();
  PoseOffset o;
  o.translate_mm = {10.0, 20.0, 30.0};  // 10 right (world +x), 20 down (world -z), 30 forward (+y)
  const CameraPose moved = offset_pose(nominal, o);
  EXPECT_LE((moved.p_WC_mm - Eigen::Vector3d(110.0, -1970.0, 480.0)).norm(), kExact);
  EXPECT_LE((moved.R_CW - nominal.R_CW).norm(), kExact);
}

TEST(CameraMotion, RotationTurnsTheCameraAboutItsCentre) {
  const CameraPose nominal = looking_along_y();
  const Eigen::Vector3d ahead = nominal.p_WC_mm + Eigen::Vector3d(0.0, 1500.0, 0.0);  // on its axis
  // Turning about the camera's y (down) by +2°: its z swings towards its x, so a point that was on
  // the axis is now at x = -d sin 2°, z = d cos 2° in the turned frame.
  PoseOffset yaw;
  yaw.rotate_deg = {0.0, 2.0, 0.0};
  const CameraPose turned = offset_pose(nominal, yaw);
  EXPECT_LE((turned.p_WC_mm - nominal.p_WC_mm).norm(), kExact);
  const Eigen::Vector3d p_C = turned.R_CW * (ahead - turned.p_WC_mm);
  EXPECT_NEAR(p_C.x(), -1500.0 * std::sin(rad(2.0)), 1e-9);
  EXPECT_NEAR(p_C.y(), 0.0, 1e-9);
  EXPECT_NEAR(p_C.z(), 1500.0 * std::cos(rad(2.0)), 1e-9);
  // Turning about its own x (right) by +3°: its z swings towards its -y (up), the point falls
  // below the axis: y = +d sin 3°.
  PoseOffset pitch;
  pitch.rotate_deg = {3.0, 0.0, 0.0};
  const Eigen::Vector3d q_C = offset_pose(nominal, pitch).R_CW * (ahead - nominal.p_WC_mm);
  EXPECT_NEAR(q_C.x(), 0.0, 1e-9);
  EXPECT_NEAR(q_C.y(), 1500.0 * std::sin(rad(3.0)), 1e-9);
  EXPECT_NEAR(q_C.z(), 1500.0 * std::cos(rad(3.0)), 1e-9);
}

TEST(CameraMotion, BumpAppliesToTheFramesAfterIt) {
  // Which frames come after the knock is the timeline's (controller::Look::from_step, tested in
  // tests/controller); here: a frame after it has the offset pose, one before it the nominal.
  const CameraPose nominal = looking_along_y();
  CameraMotion m;
  m.bump = CameraBump{10, PoseOffset{{5.0, 0.0, -3.0}, {0.5, -1.0, 0.25}}};
  const CameraPose bumped = offset_pose(nominal, m.bump->offset);
  const CameraPose before = camera_pose_at(nominal, m, false, 1);
  EXPECT_EQ(before.R_CW, nominal.R_CW);
  EXPECT_EQ(before.p_WC_mm, nominal.p_WC_mm);
  const CameraPose after = camera_pose_at(nominal, m, true, 1);
  EXPECT_EQ(after.R_CW, bumped.R_CW);
  EXPECT_EQ(after.p_WC_mm, bumped.p_WC_mm);
  // The bumped rotation is R_WC · Rx Ry Rz, written out.
  const Eigen::Matrix3d R_WC = nominal.R_CW.transpose() * rot_x(0.5) * rot_y(-1.0) * rot_z(0.25);
  EXPECT_LE((bumped.R_CW - R_WC.transpose()).norm(), kExact);
}

TEST(CameraMotion, JitterIsTheSeedsAndHasTheStatedSpread) {
  const CameraJitter j{0.4, 0.05};
  const PoseOffset a = draw_jitter(j, 1234), b = draw_jitter(j, 1234), c = draw_jitter(j, 1235);
  EXPECT_EQ(a.translate_mm, b.translate_mm);
  EXPECT_EQ(a.rotate_deg, b.rotate_deg);
  EXPECT_NE(a.translate_mm, c.translate_mm);
  // n draws from derived seeds: each component's sample std within 3 % of its σ (its standard
  // error is σ / sqrt(2 n) = 0.5 % for n = 20000) and its mean within 4 standard errors of 0.
  const int n = 20000;
  Eigen::Matrix<double, 6, 1> sum = Eigen::Matrix<double, 6, 1>::Zero(), sq = sum;
  for (int k = 0; k < n; ++k) {
    const PoseOffset o = draw_jitter(j, derive_seed(99, {static_cast<std::uint64_t>(k)}));
    Eigen::Matrix<double, 6, 1> v;
    v << o.translate_mm, o.rotate_deg;
    sum += v;
    sq += v.cwiseProduct(v);
  }
  for (int i = 0; i < 6; ++i) {
    const double sigma = i < 3 ? j.translate_mm : j.rotate_deg;
    const double mean = sum[i] / n;
    const double sd = std::sqrt((sq[i] - n * mean * mean) / (n - 1));
    EXPECT_NEAR(sd, sigma, 0.03 * sigma) << "component " << i;
    EXPECT_NEAR(mean, 0.0, 4.0 * sigma / std::sqrt(n)) << "component " << i;
  }
  // A jitter of zero draws nothing: the pose stays exactly.
  const CameraPose nominal = looking_along_y();
  const CameraPose still = camera_pose_at(nominal, CameraMotion{}, true, 77);
  EXPECT_EQ(still.R_CW, nominal.R_CW);
  EXPECT_EQ(still.p_WC_mm, nominal.p_WC_mm);
}

class WorldCameraPose : public NoMujocoWarnings {};

void expect_pose(const CameraGeometry& g, const CameraPose& p, double tol) {
  EXPECT_LE((g.R_CW - p.R_CW).norm(), tol);
  EXPECT_LE((g.p_WC_mm - p.p_WC_mm).norm(), tol * 1000.0);
}

TEST_F(WorldCameraPose, SetReadBackAndRestored) {
  World world(testing::two_camera_scene());
  const CameraGeometry before = camera_geometry(world, 1);
  const CameraPose nominal = world.nominal_camera_pose(1);
  expect_pose(before, nominal, 1e-9);
  // The scene built the camera from its spec: the same pose as camera_rotation_CW says.
  EXPECT_LE((nominal.R_CW - camera_rotation_CW(world.spec().cameras[1])).norm(), 1e-6);

  const CameraPose moved = offset_pose(nominal, PoseOffset{{10.0, -4.0, 2.0}, {1.0, 0.5, -2.0}});
  world.set_camera_pose(1, moved);
  world.forward();
  expect_pose(camera_geometry(world, 1), moved, 1e-9);
  // The other camera did not move.
  const CameraGeometry other = camera_geometry(world, 0);
  const World::State saved = world.save_state();

  world.restore_camera_pose(1);
  world.forward();
  EXPECT_EQ(camera_geometry(world, 1).R_CW, before.R_CW);
  EXPECT_EQ(camera_geometry(world, 1).p_WC_mm, before.p_WC_mm);

  world.restore_state(saved);  // the moved pose comes back with the state
  world.forward();
  expect_pose(camera_geometry(world, 1), moved, 1e-9);
  EXPECT_EQ(camera_geometry(world, 0).R_CW, other.R_CW);

  world.reset();  // and reset brings back the scene's own pose, bit for bit
  EXPECT_EQ(camera_geometry(world, 1).R_CW, before.R_CW);
  EXPECT_EQ(camera_geometry(world, 1).p_WC_mm, before.p_WC_mm);
}

TEST_F(WorldCameraPose, GeometryFromTheSpecIsTheGroundTruths) {
  // A camera with calibrated intrinsics (principal point off-centre, fx != fy) and distortion, and
  // one with fovy_deg: the geometry the scenario's checks build from the spec at a pose projects
  // as the ground truth of a world whose camera stands there.
  SceneSpec spec = testing::two_camera_scene();
  spec.cameras[1].intrinsics = Intrinsics{1600.0, 1580.0, 290.0, 250.0};
  spec.cameras[1].fovy_deg = 2.0 * std::atan(0.5 * 480 / 1580.0) * 180.0 / std::numbers::pi;
  spec.cameras[1].distortion = Distortion{-0.2, 0.05, 0.001, -0.002, 0.0};
  World world(spec);
  for (int c = 0; c < 2; ++c) {
    const CameraPose moved =
        offset_pose(world.nominal_camera_pose(c), PoseOffset{{10.0, -4.0, 2.0}, {1.0, -3.0, 2.0}});
    world.set_camera_pose(c, moved);
    world.forward();
    const CameraGeometry truth = camera_geometry(world, c);
    const CameraGeometry from_spec = camera_geometry(spec.cameras[c], moved);
    EXPECT_EQ(from_spec.name, truth.name);
    EXPECT_EQ(from_spec.K(), truth.K()) << c;
    EXPECT_TRUE(from_spec.distortion == truth.distortion) << c;
    EXPECT_EQ(from_spec.distortion.is_zero(), c == 0);
    for (const Eigen::Vector3d& p : {Eigen::Vector3d(450, -50, 200), Eigen::Vector3d(520, 60, 140),
                                     Eigen::Vector3d(380, -200, 260)}) {
      const auto a = truth.project(p), b = from_spec.project(p);
      ASSERT_TRUE(a && b) << c;
      EXPECT_LE((*a - *b).norm(), 1e-6) << c << ": " << p.transpose();
    }
  }
}

TEST_F(WorldCameraPose, StatedPoseIsTheWorldsNominalPoseAndSeesWhatIsInItsImage) {
  SceneSpec spec = testing::two_camera_scene();
  World world(spec);
  for (int c = 0; c < 2; ++c) {
    const CameraSpec& cam = spec.cameras[c];
    const CameraPose stated = stated_pose(cam), nominal = world.nominal_camera_pose(c);
    // MuJoCo keeps the camera's orientation as a quaternion of doubles: equal to rounding.
    EXPECT_LE((stated.R_CW - nominal.R_CW).norm(), 1e-9) << c;
    EXPECT_LE((stated.p_WC_mm - nominal.p_WC_mm).norm(), 1e-9) << c;
    const CameraGeometry g = camera_geometry(cam, stated);
    // The look-at point is on the optical axis, at the principal point; behind the camera is not
    // seen, and neither is a point half a pixel and more outside the image's left edge.
    EXPECT_TRUE(g.sees(cam.look_at_mm)) << c;
    EXPECT_LE((*g.project(cam.look_at_mm) - Eigen::Vector2d(g.cx_px, g.cy_px)).norm(), 1e-9);
    EXPECT_FALSE(g.sees(2.0 * cam.position_mm - cam.look_at_mm)) << c;
    const double z = g.to_camera(cam.look_at_mm).z();
    const auto at_u = [&](double u) -> Eigen::Vector3d {
      return g.p_WC_mm + g.R_CW.transpose() * Eigen::Vector3d((u - g.cx_px) / g.fx_px * z, 0.0, z);
    };
    EXPECT_TRUE(g.sees(at_u(-0.49))) << c;
    EXPECT_FALSE(g.sees(at_u(-0.51))) << c;
  }
}

}  // namespace
}  // namespace sm7::sim
