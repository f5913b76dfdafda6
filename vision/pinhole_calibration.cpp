#include "vision/pinhole_calibration.hpp"

#include <Eigen/Dense>
#include <cmath>

namespace sm7::vision {
namespace {

using Matrix34 = ProjectionMatrix;

// Hartley's normalisation: centroid to the origin, mean distance √2 (2-D) or √3 (3-D).
template <int N>
Eigen::Matrix<double, N + 1, N + 1> normaliser(const std::vector<Eigen::Matrix<double, N, 1>>& x) {
  Eigen::Matrix<double, N, 1> mean = Eigen::Matrix<double, N, 1>::Zero();
  for (const auto& p : x) mean += p;
  mean /= static_cast<double>(x.size());
  double d = 0.0;
  for (const auto& p : x) d += (p - mean).norm();
  d /= static_cast<double>(x.size());
  const double s = d > 0.0 ? std::sqrt(static_cast<double>(N)) / d : 1.0;
  Eigen::Matrix<double, N + 1, N + 1> T = Eigen::Matrix<double, N + 1, N + 1>::Identity();
  T.template topLeftCorner<N, N>() *= s;
  T.template topRightCorner<N, 1>() = -s * mean;
  return T;
}

double rms(const Matrix34& P, std::span<const PointPixel> pts) {
  double sum = 0.0;
  for (const auto& p : pts) sum += (project_pinhole(P, p.F_mm) - p.pixel_px).squaredNorm();
  return std::sqrt(sum / static_cast<double>(pts.size()));
}

}  // namespace

const char* to_string(PinholeFitStatus s) {
  switch (s) {
    case PinholeFitStatus::kConverged:
      return "converged";
    case PinholeFitStatus::kTooFewPoints:
      return "too_few_points";
    case PinholeFitStatus::kDegeneratePoints:
      return "degenerate_points";
    case PinholeFitStatus::kNonFiniteInput:
      return "non_finite_input";
  }
  return "unknown";
}

Eigen::Vector2d project_pinhole(const ProjectionMatrix& P, const Eigen::Vector3d& F_mm) {
  const Eigen::Vector3d x = P * F_mm.homogeneous();
  return x.head<2>() / x.z();
}

PinholeFit fit_pinhole(std::span<const PointPixel> points) {
  PinholeFit fit;
  if (points.size() < 6) return fit;
  std::vector<Eigen::Vector3d> X;
  std::vector<Eigen::Vector2d> u;
  for (const auto& p : points) {
    if (!p.F_mm.allFinite() || !p.pixel_px.allFinite()) {
      fit.status = PinholeFitStatus::kNonFiniteInput;
      return fit;
    }
    X.push_back(p.F_mm);
    u.push_back(p.pixel_px);
  }
  // Points on one plane: the smallest principal spread vanishes.
  {
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const auto& x : X) mean += x;
    mean /= static_cast<double>(X.size());
    Eigen::Matrix3d S = Eigen::Matrix3d::Zero();
    for (const auto& x : X) S += (x - mean) * (x - mean).transpose();
    const Eigen::Vector3d ev = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(S).eigenvalues();
    if (!(ev(0) > 1e-9 * ev(2))) {
      fit.status = PinholeFitStatus::kDegeneratePoints;
      return fit;
    }
  }
  const Eigen::Matrix4d T3 = normaliser<3>(X);
  const Eigen::Matrix3d T2 = normaliser<2>(u);
  // The DLT: two rows per point of A p = 0, p the 12 entries of the normalised P.
  Eigen::MatrixXd A(2 * points.size(), 12);
  for (size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector4d Xn = T3 * X[i].homogeneous();
    const Eigen::Vector3d un = T2 * u[i].homogeneous();
    A.row(2 * i) << Eigen::RowVector4d::Zero(), -Xn.transpose(), un.y() * Xn.transpose();
    A.row(2 * i + 1) << Xn.transpose(), Eigen::RowVector4d::Zero(), -un.x() * Xn.transpose();
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeFullV);
  const Eigen::VectorXd p = svd.matrixV().col(11);
  Matrix34 Pn;
  Pn << p.segment<4>(0).transpose(), p.segment<4>(4).transpose(), p.segment<4>(8).transpose();
  Matrix34 P = T2.inverse() * Pn * T3;
  P /= P.norm();

  // Gauss-Newton on the reprojection error over the 12 entries; the step is kept orthogonal to P
  // (the scale of P is free) and halved while it does not lower the error.
  double cost = std::pow(rms(P, points), 2);
  for (int it = 0; it < 50; ++it) {
    Eigen::Matrix<double, 12, 12> N = Eigen::Matrix<double, 12, 12>::Zero();
    Eigen::Matrix<double, 12, 1> g = Eigen::Matrix<double, 12, 1>::Zero();
    for (const auto& pt : points) {
      const Eigen::Vector4d Xh = pt.F_mm.homogeneous();
      const Eigen::Vector3d x = P * Xh;
      const Eigen::Vector2d proj = x.head<2>() / x.z();
      Eigen::Matrix<double, 2, 12> J = Eigen::Matrix<double, 2, 12>::Zero();
      J.block<1, 4>(0, 0) = Xh.transpose() / x.z();
      J.block<1, 4>(0, 8) = -proj.x() * Xh.transpose() / x.z();
      J.block<1, 4>(1, 4) = Xh.transpose() / x.z();
      J.block<1, 4>(1, 8) = -proj.y() * Xh.transpose() / x.z();
      N += J.transpose() * J;
      g += J.transpose() * (pt.pixel_px - proj);
    }
    Eigen::Matrix<double, 12, 1> pv;
    pv << P.row(0).transpose(), P.row(1).transpose(), P.row(2).transpose();
    // Fix the scale: add pv pvᵀ to the normal matrix (the null direction gets a unit curvature).
    N += pv * pv.transpose() * N.trace() / 12.0;
    const Eigen::Matrix<double, 12, 1> step = N.ldlt().solve(g);
    if (!step.allFinite()) break;
    ++fit.iterations;
    double alpha = 1.0;
    bool lowered = false;
    for (int h = 0; h < 30; ++h, alpha *= 0.5) {
      Eigen::Matrix<double, 12, 1> q = pv + alpha * step;
      Matrix34 Q;
      Q << q.segment<4>(0).transpose(), q.segment<4>(4).transpose(), q.segment<4>(8).transpose();
      Q /= Q.norm();
      const double c = std::pow(rms(Q, points), 2);
      if (c < cost) {
        const bool small = cost - c <= 1e-14 * cost;
        P = Q;
        cost = c;
        lowered = !small;
        break;
      }
    }
    if (!lowered) break;
  }
  fit.P = P;
  fit.rms_px = std::sqrt(cost);
  fit.status = std::isfinite(cost) ? PinholeFitStatus::kConverged : PinholeFitStatus::kNonFiniteInput;
  return fit;
}

Triangulation triangulate(const std::vector<ProjectionMatrix>& P,
                          const std::vector<Eigen::Vector2d>& pixel_px) {
  Triangulation t;
  if (P.size() < 2 || P.size() != pixel_px.size()) return t;
  // Linear: each camera gives u (P3 X) − P1 X = 0 and v (P3 X) − P2 X = 0, X homogeneous.
  Eigen::MatrixXd A(2 * P.size(), 4);
  for (size_t k = 0; k < P.size(); ++k) {
    A.row(2 * k) = pixel_px[k].x() * P[k].row(2) - P[k].row(0);
    A.row(2 * k + 1) = pixel_px[k].y() * P[k].row(2) - P[k].row(1);
  }
  const Eigen::Vector4d X = Eigen::JacobiSVD<Eigen::MatrixXd>(A, Eigen::ComputeFullV).matrixV().col(3);
  if (!(std::abs(X(3)) > 0.0)) return t;
  Eigen::Vector3d F = X.head<3>() / X(3);
  // Gauss-Newton on the reprojection error.
  for (int it = 0; it < 20; ++it) {
    Eigen::Matrix3d N = Eigen::Matrix3d::Zero();
    Eigen::Vector3d g = Eigen::Vector3d::Zero();
    for (size_t k = 0; k < P.size(); ++k) {
      const Eigen::Vector3d x = P[k] * F.homogeneous();
      const Eigen::Vector2d proj = x.head<2>() / x.z();
      Eigen::Matrix<double, 2, 3> J;
      J.row(0) = (P[k].block<1, 3>(0, 0) - proj.x() * P[k].block<1, 3>(2, 0)) / x.z();
      J.row(1) = (P[k].block<1, 3>(1, 0) - proj.y() * P[k].block<1, 3>(2, 0)) / x.z();
      N += J.transpose() * J;
      g += J.transpose() * (pixel_px[k] - proj);
    }
    const Eigen::Vector3d step = N.ldlt().solve(g);
    if (!step.allFinite()) break;
    F += step;
    if (step.norm() < 1e-12 * (1.0 + F.norm())) break;
  }
  t.ok = F.allFinite();
  t.F_mm = F;
  for (size_t k = 0; k < P.size(); ++k) {
    t.residual_px.push_back((project_pinhole(P[k], F) - pixel_px[k]).norm());
  }
  return t;
}

}  // namespace sm7::vision
