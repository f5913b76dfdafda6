// The six-parameter vision system model, equation (3).
#include "vision/camera_model.hpp"

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <cmath>

namespace sm7::vision {

// (3): C11..C23 from the unnormalised quaternion C1..C4. [C11 C12 C13] is |q|² times the first
// column of the rotation matrix of the Hamilton quaternion (w, x, y, z) = (C1, C2, C3, C4), [C21
// C22 C23] its second column (so the matrix is s times the first two rows of R(q)ᵀ).
Eigen::Matrix<double, 2, 3> model_matrix(const CameraParams& C) {
  const double c1 = C(0), c2 = C(1), c3 = C(2), c4 = C(3);
  Eigen::Matrix<double, 2, 3> M;
  M << c1 * c1 + c2 * c2 - c3 * c3 - c4 * c4, 2.0 * (c2 * c3 + c1 * c4), 2.0 * (c2 * c4 - c1 * c3),
      2.0 * (c2 * c3 - c1 * c4), c1 * c1 - c2 * c2 + c3 * c3 - c4 * c4, 2.0 * (c3 * c4 + c1 * c2);
  return M;
}

// (3): Xm = C11 Fx + C12 Fy + C13 Fz + C5, Ym = C21 Fx + C22 Fy + C23 Fz + C6.
Eigen::Vector2d project(const CameraParams& C, const Eigen::Vector3d& F_mm) {
  return model_matrix(C) * F_mm + C.tail<2>();
}

// d(3)/dC, differentiated by hand; tests check it against central differences.
Eigen::Matrix<double, 2, 6> jacobian_wrt_params(const CameraParams& C,
                                                const Eigen::Vector3d& F_mm) {
  const double c1 = C(0), c2 = C(1), c3 = C(2), c4 = C(3);
  const double fx = F_mm.x(), fy = F_mm.y(), fz = F_mm.z();
  Eigen::Matrix<double, 2, 6> J;
  J(0, 0) = 2.0 * (c1 * fx + c4 * fy - c3 * fz);
  J(0, 1) = 2.0 * (c2 * fx + c3 * fy + c4 * fz);
  J(0, 2) = 2.0 * (-c3 * fx + c2 * fy - c1 * fz);
  J(0, 3) = 2.0 * (-c4 * fx + c1 * fy + c2 * fz);
  J(0, 4) = 1.0;
  J(0, 5) = 0.0;
  J(1, 0) = 2.0 * (-c4 * fx + c1 * fy + c2 * fz);
  J(1, 1) = 2.0 * (c3 * fx - c2 * fy + c1 * fz);
  J(1, 2) = 2.0 * (c2 * fx + c3 * fy + c4 * fz);
  J(1, 3) = 2.0 * (-c1 * fx - c4 * fy + c3 * fz);
  J(1, 4) = 0.0;
  J(1, 5) = 1.0;
  return J;
}

CameraParams normalise_sign(const CameraParams& C) {
  CameraParams out = C;
  for (int i = 0; i < 4; ++i) {
    if (C(i) == 0.0) continue;
    if (C(i) < 0.0) out.head<4>() = -C.head<4>();
    break;
  }
  return out;
}

CameraParams params_from_model(const Eigen::Matrix<double, 2, 3>& M, const Eigen::Vector2d& t_px) {
  CameraParams C = CameraParams::Zero();
  C.tail<2>() = t_px;
  // nearest s [r1; r2]: the polar factor U Vᵀ of M = U Σ Vᵀ, s = (σ1 + σ2) / 2.
  const Eigen::JacobiSVD<Eigen::Matrix<double, 2, 3>> svd(
      M, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const double s = 0.5 * (svd.singularValues()(0) + svd.singularValues()(1));
  if (!(s > 0.0)) return C;
  const Eigen::Matrix<double, 2, 3> rows = svd.matrixU() * svd.matrixV().leftCols<2>().transpose();
  // complete the rotation: Rᵀ = [r1; r2; r1 × r2] is proper, and (3) is s times Rᵀ's top two rows.
  Eigen::Matrix3d Rt;
  Rt.row(0) = rows.row(0);
  Rt.row(1) = rows.row(1);
  Rt.row(2) = rows.row(0).cross(rows.row(1));
  const Eigen::Quaterniond q(Eigen::Matrix3d(Rt.transpose()));
  C.head<4>() << q.w(), q.x(), q.y(), q.z();
  C.head<4>() *= std::sqrt(s) / q.norm();
  return normalise_sign(C);
}

}  // namespace sm7::vision
