#pragma once
// The paper's six-parameter vision system model, equation (3) (docs/paper.md):
//
//   Xm = C11 Fx + C12 Fy + C13 Fz + C5        C11 = C1²+C2²−C3²−C4²   C12 = 2(C2C3+C1C4)   C13 = 2(C2C4−C1C3)
//   Ym = C21 Fx + C22 Fy + C23 Fz + C6        C21 = 2(C2C3−C1C4)      C22 = C1²−C2²+C3²−C4²   C23 = 2(C3C4+C1C2)
//
// An orthographic projection scaled by |C1..C4|², C1..C4 an unnormalised rotation quaternion. C and
// (−C1, −C2, −C3, −C4, C5, C6) give the same model. F is in millimetres, (Xm, Ym) in pixels.
#include <Eigen/Core>

namespace sm7::vision {

using CameraParams = Eigen::Matrix<double, 6, 1>;  // C1..C6

// The 2x3 matrix [C11 C12 C13; C21 C22 C23] of equation (3).
Eigen::Matrix<double, 2, 3> model_matrix(const CameraParams& C);

// (Xm, Ym) of equation (3) for a point F (mm).
Eigen::Vector2d project(const CameraParams& C, const Eigen::Vector3d& F_mm);

// d(Xm, Ym)/dC, 2x6, analytic.
Eigen::Matrix<double, 2, 6> jacobian_wrt_params(const CameraParams& C, const Eigen::Vector3d& F_mm);

// d(Xm, Ym)/dF, 2x3 (= model_matrix(C)).
inline Eigen::Matrix<double, 2, 3> jacobian_wrt_point(const CameraParams& C) {
  return model_matrix(C);
}

// The sign-normalised representative of {C, −C}: C1 >= 0 (ties broken by the next non-zero of C2..C4).
CameraParams normalise_sign(const CameraParams& C);

// The inverse of (model_matrix, C5..C6): the C whose equation (3) is the scaled-orthographic matrix
// nearest to M in the Frobenius norm (s [r1; r2], r1 and r2 orthonormal rows, s = mean singular
// value of M), with translation t = (C5, C6). Exact when M already is s [r1; r2]. Sign-normalised.
// M = 0 gives C1..C4 = 0.
CameraParams params_from_model(const Eigen::Matrix<double, 2, 3>& M, const Eigen::Vector2d& t_px);

}  // namespace sm7::vision
