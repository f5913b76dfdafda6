// The six-parameter model of equation (3): its Jacobian, its structure and its sign gauge.
#include "vision/camera_model.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <Eigen/SVD>

#include "core/random.hpp"

namespace sm7::vision {
namespace {

// Quaternion parts with sigma 0.6, translation uniform in ±400 px (drawn in that order).
CameraParams random_params(CounterRng& rng) {
  CameraParams C;
  for (int i = 0; i < 4; ++i) C(i) = 0.6 * rng.normal();
  for (int i = 4; i < 6; ++i) C(i) = 400.0 * (2.0 * rng.uniform() - 1.0);
  return C;
}

// Uniform in ±700 mm per axis.
Eigen::Vector3d random_point(CounterRng& rng) {
  Eigen::Vector3d p;
  for (int i = 0; i < 3; ++i) p(i) = 700.0 * (2.0 * rng.uniform() - 1.0);
  return p;
}

TEST(CameraModel, ProjectIsEquationThreeWrittenOut) {
  // the header's formulas typed in again, independently of model_matrix.
  CameraParams C;
  C << 0.9, -0.2, 0.3, 0.4, 120.0, -35.0;
  const Eigen::Vector3d F(450.0, -20.0, 180.0);
  const double c1 = 0.9, c2 = -0.2, c3 = 0.3, c4 = 0.4;
  const double xm = (c1 * c1 + c2 * c2 - c3 * c3 - c4 * c4) * F.x() +
                    2 * (c2 * c3 + c1 * c4) * F.y() + 2 * (c2 * c4 - c1 * c3) * F.z() + 120.0;
  const double ym = 2 * (c2 * c3 - c1 * c4) * F.x() +
                    (c1 * c1 - c2 * c2 + c3 * c3 - c4 * c4) * F.y() +
                    2 * (c3 * c4 + c1 * c2) * F.z() - 35.0;
  // a few roundings of values ~500 px.
  EXPECT_NEAR(project(C, F).x(), xm, 1e-12);
  EXPECT_NEAR(project(C, F).y(), ym, 1e-12);
  EXPECT_EQ(jacobian_wrt_point(C), model_matrix(C));
}

TEST(CameraModel, JacobianMatchesCentralDifferences) {
  CounterRng rng(11);
  for (int trial = 0; trial < 50; ++trial) {
    const CameraParams C = random_params(rng);
    const Eigen::Vector3d F = random_point(rng);
    const Eigen::Matrix<double, 2, 6> J = jacobian_wrt_params(C, F);
    const double h = 1e-5;
    for (int k = 0; k < 6; ++k) {
      CameraParams Cp = C, Cm = C;
      Cp(k) += h;
      Cm(k) -= h;
      const Eigen::Vector2d fd = (project(Cp, F) - project(Cm, F)) / (2 * h);
      // (3) is quadratic in C, so the central difference has no truncation error; what is left is
      // rounding, ~eps * |pixel| / h ~ 1e-16 * 2000 / 1e-5 = 2e-8.
      EXPECT_NEAR(J(0, k), fd.x(), 1e-7) << "trial " << trial << " column " << k;
      EXPECT_NEAR(J(1, k), fd.y(), 1e-7) << "trial " << trial << " column " << k;
    }
  }
}

TEST(CameraModel, RowsAreOrthogonalWithNormQuaternionSquared) {
  CounterRng rng(12);
  for (int trial = 0; trial < 100; ++trial) {
    const CameraParams C = random_params(rng);
    const Eigen::Matrix<double, 2, 3> M = model_matrix(C);
    const double s = C.head<4>().squaredNorm();
    // entries ~s; products of two rounded entries, relative eps level.
    EXPECT_NEAR(M.row(0).dot(M.row(1)), 0.0, 1e-14 * s * s);
    EXPECT_NEAR(M.row(0).norm(), s, 1e-14 * s);
    EXPECT_NEAR(M.row(1).norm(), s, 1e-14 * s);
  }
}

TEST(CameraModel, MatrixIsScaledTransposedRotationOfTheHamiltonQuaternion) {
  // Eigen's Quaterniond(w, x, y, z) is the Hamilton convention; (3) is s times the top two rows of
  // R(q)ᵀ with (w, x, y, z) = (C1, C2, C3, C4). This pins down the convention params_from_model
  // uses.
  CounterRng rng(13);
  for (int trial = 0; trial < 100; ++trial) {
    const CameraParams C = random_params(rng);
    const double s = C.head<4>().squaredNorm();
    const Eigen::Quaterniond q(C(0), C(1), C(2), C(3));
    const Eigen::Matrix3d Rt = q.normalized().toRotationMatrix().transpose();
    EXPECT_LE((model_matrix(C) - s * Rt.topRows<2>()).norm(), 1e-14 * s);
  }
}

TEST(CameraModel, NormaliseSignKeepsTheModel) {
  CounterRng rng(14);
  for (int trial = 0; trial < 100; ++trial) {
    const CameraParams C = random_params(rng);
    CameraParams minus = C;
    minus.head<4>() = -C.head<4>();
    const CameraParams n = normalise_sign(C);
    EXPECT_EQ(n, normalise_sign(minus));  // one representative of {C, −C}
    EXPECT_GE(n(0), 0.0);
    // (3) is even in C1..C4: exactly the same products, so bit-identical.
    EXPECT_EQ(model_matrix(n), model_matrix(C));
    EXPECT_EQ(model_matrix(minus), model_matrix(C));
    EXPECT_TRUE(n(0) == C(0) || n(0) == -C(0));
  }
}

TEST(CameraModel, NormaliseSignBreaksTiesOnLaterComponents) {
  CameraParams C;
  C << 0.0, -0.5, 0.2, 0.1, 1.0, 2.0;
  CameraParams expected;
  expected << 0.0, 0.5, -0.2, -0.1, 1.0, 2.0;
  EXPECT_EQ(normalise_sign(C), expected);
  C << 0.0, 0.0, 0.0, -0.3, 1.0, 2.0;
  expected << 0.0, 0.0, 0.0, 0.3, 1.0, 2.0;
  EXPECT_EQ(normalise_sign(C), expected);
}

TEST(CameraModel, ParamsFromModelInvertsTheModel) {
  CounterRng rng(15);
  for (int trial = 0; trial < 100; ++trial) {
    const CameraParams C = random_params(rng);
    const CameraParams back = params_from_model(model_matrix(C), C.tail<2>());
    // the SVD, the rotation-to-quaternion conversion and a square root: a few tens of eps relative.
    EXPECT_LE((back - normalise_sign(C)).norm(), 1e-12 * (1.0 + C.norm())) << "trial " << trial;
  }
}

TEST(CameraModel, ParamsFromModelProjectsOntoTheNearestScaledOrthographic) {
  // a perturbed s R₂ comes back as the polar factor scaled by the mean singular value.
  CounterRng rng(16);
  for (int trial = 0; trial < 50; ++trial) {
    Eigen::Matrix<double, 2, 3> M = model_matrix(random_params(rng));
    for (int i = 0; i < 6; ++i) M(i) += 0.05 * rng.normal();
    const Eigen::Matrix<double, 2, 3> P =
        model_matrix(params_from_model(M, Eigen::Vector2d::Zero()));
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(Eigen::MatrixXd(M),
                                                Eigen::ComputeThinU | Eigen::ComputeThinV);
    const double s = svd.singularValues().mean();
    const Eigen::Matrix<double, 2, 3> expected = s * svd.matrixU() * svd.matrixV().transpose();
    EXPECT_LE((P - expected).norm(), 1e-12 * (1.0 + s));
  }
}

TEST(CameraModel, ParamsFromZeroMatrixHasZeroQuaternion) {
  const CameraParams C = params_from_model(Eigen::Matrix<double, 2, 3>::Zero(), {3.0, 4.0});
  EXPECT_EQ(C.head<4>(), Eigen::Vector4d::Zero());
  EXPECT_EQ(C.tail<2>(), Eigen::Vector2d(3.0, 4.0));
}

}  // namespace
}  // namespace sm7::vision
