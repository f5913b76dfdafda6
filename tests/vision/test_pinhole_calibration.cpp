// The pinhole calibration of the calibrated baseline (vision/pinhole_calibration.hpp) on a known
// camera: K [R | t] written out here, its pixels of a 3-D grid, with and without seeded noise.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "core/random.hpp"

#include "vision/pinhole_calibration.hpp"

namespace sm7::vision {
namespace {

// A camera 2.2 m from (480, -50, 200) mm, f = 1800 px, principal point (319.5, 239.5).
ProjectionMatrix known_camera() {
  const Eigen::Vector3d centre(480.0, -50.0, 200.0);
  const Eigen::Vector3d eye = centre + 2200.0 * Eigen::Vector3d(0.8, 0.3, 0.52).normalized();
  const Eigen::Vector3d z = (centre - eye).normalized();                     // forward
  const Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ()).normalized();  // right
  const Eigen::Vector3d y = z.cross(x);                                      // down
  Eigen::Matrix3d R;
  R.row(0) = x.transpose();
  R.row(1) = y.transpose();
  R.row(2) = z.transpose();
  Eigen::Matrix3d K;
  K << 1800, 0, 319.5, 0, 1800, 239.5, 0, 0, 1;
  ProjectionMatrix P;
  P.leftCols<3>() = K * R;
  P.col(3) = -K * R * eye;
  return P;
}

Eigen::Vector2d pixel(const ProjectionMatrix& P, const Eigen::Vector3d& X) {
  const Eigen::Vector3d x = P * X.homogeneous();
  return {x(0) / x(2), x(1) / x(2)};
}

std::vector<PointPixel> grid_points(const ProjectionMatrix& P, double noise_px,
                                    std::uint64_t seed) {
  CounterRng rng(seed);
  std::vector<PointPixel> pts;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) {
        const Eigen::Vector3d X(380.0 + 100.0 * i, -250.0 + 150.0 * j, 120.0 + 60.0 * k);
        pts.push_back({X, pixel(P, X) + noise_px * Eigen::Vector2d(rng.normal(), rng.normal())});
      }
  return pts;
}

TEST(PinholeCalibration, ExactPixelsGiveTheCameraUpToScale) {
  const ProjectionMatrix P = known_camera();
  const PinholeFit fit = fit_pinhole(grid_points(P, 0.0, 1));
  ASSERT_TRUE(fit.ok()) << to_string(fit.status);
  EXPECT_LT(fit.rms_px, 1e-6);
  const ProjectionMatrix Pn = P / P.norm();
  const double sign = (fit.P.cwiseProduct(Pn)).sum() > 0 ? 1.0 : -1.0;
  EXPECT_LT((sign * fit.P - Pn).norm(), 1e-9);
  // Points off the grid project where the camera puts them.
  for (const Eigen::Vector3d& X :
       {Eigen::Vector3d(512.9, -243.7, 132.3), Eigen::Vector3d(350.0, 100.0, 250.0)}) {
    EXPECT_LT((project_pinhole(fit.P, X) - pixel(P, X)).norm(), 1e-6);
  }
}

TEST(PinholeCalibration, NoisyPixelsFitToTheNoise) {
  // 0.1 px noise on 27 points: the reprojection rms is about the noise (54 residuals, 11
  // parameters: sqrt(43/54) 0.1 px = 0.09 px expected) and points inside the grid project within
  // a few tenths of a pixel.
  const ProjectionMatrix P = known_camera();
  const PinholeFit fit = fit_pinhole(grid_points(P, 0.1, 3));
  ASSERT_TRUE(fit.ok());
  EXPECT_GT(fit.rms_px, 0.05);
  EXPECT_LT(fit.rms_px, 0.13);
  EXPECT_LT((project_pinhole(fit.P, {480, -100, 150}) - pixel(P, {480, -100, 150})).norm(), 0.3);
}

TEST(PinholeCalibration, RefusesTooFewPlanarAndNonFinitePoints) {
  const ProjectionMatrix P = known_camera();
  auto pts = grid_points(P, 0.0, 1);
  EXPECT_EQ(fit_pinhole(std::span(pts).first(5)).status, PinholeFitStatus::kTooFewPoints);
  std::vector<PointPixel> planar;
  for (const auto& p : pts)
    if (p.F_mm.z() == 120.0) planar.push_back(p);
  EXPECT_EQ(fit_pinhole(planar).status, PinholeFitStatus::kDegeneratePoints);
  pts[4].pixel_px.x() = NAN;
  EXPECT_EQ(fit_pinhole(pts).status, PinholeFitStatus::kNonFiniteInput);
}

TEST(Triangulation, RecoversAPointFromTwoAndThreeCameras) {
  const ProjectionMatrix A = known_camera();
  // A second and third camera: the first turned about the vertical through the workspace centre.
  auto turned = [&](double deg) {
    const Eigen::Vector3d c(480.0, -50.0, 200.0);
    Eigen::Affine3d T = Eigen::Translation3d(c) *
                        Eigen::AngleAxisd(deg * M_PI / 180.0, Eigen::Vector3d::UnitZ()) *
                        Eigen::Translation3d(-c);
    return ProjectionMatrix(A * T.matrix());
  };
  const std::vector<ProjectionMatrix> P{A, turned(50.0), turned(-45.0)};
  const Eigen::Vector3d X(512.949, -243.686, 132.3);
  std::vector<Eigen::Vector2d> px;
  for (const auto& p : P) px.push_back(pixel(p, X));
  const Triangulation t3 = triangulate(P, px);
  ASSERT_TRUE(t3.ok);
  EXPECT_LT((t3.F_mm - X).norm(), 1e-6);
  for (double r : t3.residual_px) EXPECT_LT(r, 1e-6);
  const Triangulation t2 = triangulate({P[0], P[1]}, {px[0], px[1]});
  ASSERT_TRUE(t2.ok);
  EXPECT_LT((t2.F_mm - X).norm(), 1e-6);
  EXPECT_FALSE(triangulate({P[0]}, {px[0]}).ok);
}

}  // namespace
}  // namespace sm7::vision
