// Parameter estimation, equations (4), (5) and (8).
//
// fit_camera:
//   1. checks the input: finite, weights >= 0, >= 3 weighted samples, F's not on a line or a point;
//   2. builds start values from the data alone: weighted linear fits of the pixels against F,
//      projected onto the model's scaled-orthographic form (params_from_model). If the F's span
//      3-D, the affine fit [M t] (8 unknowns) is one start. In any case the fit in the F's
//      principal plane (2x2 + t, 6 unknowns) gives two more: the plane leaves the matrix's
//      out-of-plane column free up to a sign (the planar two-fold ambiguity), so both signs are
//      tried;
//   3. runs Gauss-Newton (5) from each start and keeps the converged run of lowest cost (4).
// Coplanar F's (3 samples always are) thus still get a start that fits their plane exactly; but
// both signs fit them equally well (the mirror solutions), and the fit then says kAmbiguous.
// The weights are scaled to a mean of 1 first: the same least-squares problem gives the same C
// whatever the scale of W (bit for bit when the scale is a power of two).
#include "vision/parameter_estimator.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <Eigen/SVD>
#include <cmath>
#include <limits>
#include <optional>

namespace sm7::vision {
namespace {

using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Vector6d = Eigen::Matrix<double, 6, 1>;

bool finite(const Eigen::Ref<const Eigen::MatrixXd>& m) {
  return m.allFinite();
}

// (4): J(C) = Σ_i w_i |pixel_i − (Xm, Ym)_i|², and the size of its rounding error: each residual
// component is computed to about δr = 8 eps (|pixel| + |C11..C23| |F| + |C5..C6|), so J to
// Σ_i w_i (2 |r_i| δr_i + δr_i²). Below that floor, differences of J are noise.
struct Cost {
  double J = 0.0;
  double floor = 0.0;
};

Cost cost(const CameraParams& C, const std::vector<Sample>& used) {
  constexpr double kEps = std::numeric_limits<double>::epsilon();
  const Eigen::Matrix<double, 2, 3> M = model_matrix(C);
  Cost c;
  for (const Sample& s : used) {
    const Eigen::Vector2d model = M * s.F_mm + C.tail<2>();
    const Eigen::Vector2d r = s.pixel_px - model;
    const Eigen::Vector2d dr =
        8.0 * kEps *
        (s.pixel_px.cwiseAbs() + M.cwiseAbs() * s.F_mm.cwiseAbs() + C.tail<2>().cwiseAbs());
    c.J += s.weight * r.squaredNorm();
    c.floor += s.weight * (2.0 * r.cwiseAbs().dot(dr) + dr.squaredNorm());
  }
  return c;
}

// AᵀWA and AᵀWR of (5) at C, and their solve. The normal matrix is scaled to a unit diagonal
// (columns of A differ by units: px per √(px/mm) for C1..C4, px per px for C5, C6) before its
// conditioning is judged and it is inverted.
struct NormalEquations {
  Matrix6d N = Matrix6d::Zero();  // AᵀWA
  Vector6d g = Vector6d::Zero();  // AᵀWR, R = observed − modelled
};

NormalEquations normal_equations(const CameraParams& C, const std::vector<Sample>& used) {
  NormalEquations ne;
  for (const Sample& s : used) {
    const Eigen::Matrix<double, 2, 6> A = jacobian_wrt_params(C, s.F_mm);
    const Eigen::Vector2d R = s.pixel_px - project(C, s.F_mm);
    ne.N.noalias() += s.weight * A.transpose() * A;
    ne.g.noalias() += s.weight * A.transpose() * R;
  }
  return ne;
}

// (AᵀWA)⁻¹, or nullopt when AᵀWA is singular or ill-conditioned beyond rcond.
std::optional<Matrix6d> inverse(const Matrix6d& N, double rcond) {
  const Vector6d d = N.diagonal();
  if (!finite(d) || (d.array() <= 0.0).any()) return std::nullopt;
  const Vector6d d_inv_sqrt = d.array().sqrt().inverse();
  const Matrix6d Ns = d_inv_sqrt.asDiagonal() * N * d_inv_sqrt.asDiagonal();
  const Eigen::SelfAdjointEigenSolver<Matrix6d> eig(Ns);
  if (eig.info() != Eigen::Success) return std::nullopt;
  const Vector6d lambda = eig.eigenvalues();  // ascending
  if (!(lambda(0) > rcond * lambda(5))) return std::nullopt;
  const Matrix6d Ns_inv =
      eig.eigenvectors() * lambda.cwiseInverse().asDiagonal() * eig.eigenvectors().transpose();
  return Matrix6d(d_inv_sqrt.asDiagonal() * Ns_inv * d_inv_sqrt.asDiagonal());
}

struct Run {
  FitStatus status = FitStatus::kMaxIterations;
  CameraParams C = CameraParams::Zero();
  double J = 0.0;
  int iterations = 0;
};

// Gauss-Newton (5): C_{j+1} = C_j + ΔC, ΔC = (AᵀWA)⁻¹AᵀWR. Stopping rules, checked on each step:
//   - the step is small: |ΔC| <= step_tolerance (1 + |C|), or
//   - the decrease (5) predicts, AᵀWR·ΔC, is below cost_tolerance J or below J's rounding floor
//     (with pixel noise the cost and the step cannot get more exact than that)
//   -> the step is taken and the run has converged;
//   - max_iterations steps without either -> kMaxIterations (the last iterate is returned).
// The paper's full step is taken whenever it does not raise the cost beyond its rounding floor;
// otherwise it is halved, up to 40 times. If no fraction lowers the cost although (5) predicts a
// decrease above the floor, the run has failed (kDiverged); so has it if C or J turn non-finite.
Run gauss_newton(CameraParams C, const std::vector<Sample>& used, const FitOptions& options) {
  Cost c = cost(C, used);
  if (!std::isfinite(c.J)) return {FitStatus::kDiverged, C, c.J, 0};
  for (int it = 1; it <= options.max_iterations; ++it) {
    const NormalEquations ne = normal_equations(C, used);
    const std::optional<Matrix6d> N_inv = inverse(ne.N, options.singular_rcond);
    if (!N_inv) return {FitStatus::kSingularNormalMatrix, C, c.J, it - 1};
    const Vector6d dC = *N_inv * ne.g;
    if (!finite(dC)) return {FitStatus::kDiverged, C, c.J, it - 1};
    const double predicted = ne.g.dot(dC);
    const bool small = dC.norm() <= options.step_tolerance * (1.0 + C.norm()) ||
                       predicted <= options.cost_tolerance * c.J + c.floor;

    double alpha = 1.0;
    CameraParams C_next = C + dC;
    Cost c_next = cost(C_next, used);
    for (int halving = 0; !(c_next.J <= c.J + c.floor) && halving < 40; ++halving) {
      alpha *= 0.5;
      C_next = C + alpha * dC;
      c_next = cost(C_next, used);
    }
    if (!(c_next.J <= c.J + c.floor)) {
      return {small ? FitStatus::kConverged : FitStatus::kDiverged, C, c.J, it};
    }
    C = C_next;
    c = c_next;
    if (!finite(C) || !std::isfinite(c.J)) return {FitStatus::kDiverged, C, c.J, it};
    if (small) return {FitStatus::kConverged, C, c.J, it};
  }
  return {FitStatus::kMaxIterations, C, c.J, options.max_iterations};
}

// Weighted means and principal axes of the used samples.
struct Geometry {
  double w_sum = 0.0;
  Eigen::Vector3d F_mean = Eigen::Vector3d::Zero();
  Eigen::Vector2d pixel_mean = Eigen::Vector2d::Zero();
  Eigen::Vector3d spread =
      Eigen::Vector3d::Zero();  // singular values of √w (F − F_mean), descending
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();  // columns: the principal directions
};

Geometry geometry(const std::vector<Sample>& used) {
  Geometry g;
  for (const Sample& s : used) {
    g.w_sum += s.weight;
    g.F_mean += s.weight * s.F_mm;
    g.pixel_mean += s.weight * s.pixel_px;
  }
  g.F_mean /= g.w_sum;
  g.pixel_mean /= g.w_sum;
  Eigen::MatrixX3d D(used.size(), 3);
  for (std::size_t i = 0; i < used.size(); ++i) {
    D.row(i) = std::sqrt(used[i].weight) * (used[i].F_mm - g.F_mean).transpose();
  }
  const Eigen::JacobiSVD<Eigen::MatrixX3d> svd(D, Eigen::ComputeFullV);
  g.spread = svd.singularValues();
  g.axes = svd.matrixV();
  return g;
}

// Start values (see the top of the file). Σ_i w_i δp_i d_iᵀ, with d the centred F and δp the
// centred pixel, against Σ_i w_i d_i d_iᵀ = V diag(spread²) Vᵀ gives the linear fits.
std::vector<CameraParams> start_values(const std::vector<Sample>& used, const Geometry& g,
                                       double tolerance) {
  Eigen::Matrix<double, 2, 3> cross = Eigen::Matrix<double, 2, 3>::Zero();
  for (const Sample& s : used) {
    cross += s.weight * (s.pixel_px - g.pixel_mean) * (s.F_mm - g.F_mean).transpose();
  }
  // in principal coordinates: column k of (cross V) / spread_k² is the fitted matrix along axis k.
  const Eigen::Matrix<double, 2, 3> cross_V = cross * g.axes;
  std::vector<CameraParams> starts;
  auto add = [&](const Eigen::Matrix<double, 2, 3>& M) {
    const Eigen::Vector2d t = g.pixel_mean - M * g.F_mean;
    starts.push_back(params_from_model(M, t));
  };

  // the full affine fit, when the F's span 3-D.
  if (g.spread(2) > tolerance * g.spread(0)) {
    Eigen::Matrix<double, 2, 3> M_V = cross_V;
    for (int k = 0; k < 3; ++k) M_V.col(k) /= g.spread(k) * g.spread(k);
    add(M_V * g.axes.transpose());
  }

  // the fit in the principal plane, A2 = U diag(σ1, σ2) Wᵀ: s = σ1, in-plane block B = A2 / s and
  // the out-of-plane column c = ±√(1 − (σ2/σ1)²) u2 make [B c] orthonormal rows (B Bᵀ + c cᵀ = I).
  Eigen::Matrix2d A2;
  A2.col(0) = cross_V.col(0) / (g.spread(0) * g.spread(0));
  A2.col(1) = cross_V.col(1) / (g.spread(1) * g.spread(1));
  const Eigen::JacobiSVD<Eigen::Matrix2d> svd(A2, Eigen::ComputeFullU);
  const double s = svd.singularValues()(0);
  if (s > 0.0) {
    const double ratio = svd.singularValues()(1) / s;
    const Eigen::Vector2d c = std::sqrt(std::max(0.0, 1.0 - ratio * ratio)) * svd.matrixU().col(1);
    const Eigen::Matrix<double, 3, 2> P = g.axes.leftCols<2>();
    const Eigen::Vector3d n = g.axes.col(2);
    for (double sign : {1.0, -1.0}) {
      add(s * (A2 / s * P.transpose() + sign * c * n.transpose()));
    }
  }
  return starts;
}

}  // namespace

const char* to_string(FitStatus s) {
  switch (s) {
    case FitStatus::kConverged:
      return "converged";
    case FitStatus::kMaxIterations:
      return "max_iterations";
    case FitStatus::kTooFewSamples:
      return "too_few_samples";
    case FitStatus::kDegenerateSamples:
      return "degenerate_samples";
    case FitStatus::kSingularNormalMatrix:
      return "singular_normal_matrix";
    case FitStatus::kNonFiniteInput:
      return "non_finite_input";
    case FitStatus::kDiverged:
      return "diverged";
    case FitStatus::kIllConditioned:
      return "ill_conditioned";
    case FitStatus::kAmbiguous:
      return "ambiguous";
    case FitStatus::kInconsistentSamples:
      return "inconsistent_samples";
  }
  return "unknown";
}

// (8): e_rms = sqrt(Σ_i (e_x^i² + e_y^i²) / n), unweighted. 0 for no samples.
double fit_rms_px(const CameraParams& C, std::span<const Sample> samples) {
  if (samples.empty()) return 0.0;
  double sum = 0.0;
  for (const Sample& s : samples) sum += (s.pixel_px - project(C, s.F_mm)).squaredNorm();
  return std::sqrt(sum / static_cast<double>(samples.size()));
}

FitResult fit_camera(std::span<const Sample> samples, const FitOptions& options) {
  FitResult result;
  std::vector<Sample> used;
  for (const Sample& s : samples) {
    if (!s.F_mm.allFinite() || !s.pixel_px.allFinite() || !std::isfinite(s.weight) ||
        s.weight < 0.0) {
      result.status = FitStatus::kNonFiniteInput;
      return result;
    }
    if (s.weight > 0.0) used.push_back(s);
  }
  result.samples_used = static_cast<int>(used.size());
  if (used.size() < static_cast<std::size_t>(kMinFitSamples)) {
    result.status = FitStatus::kTooFewSamples;
    return result;
  }
  // W scaled to a mean weight of 1 (see the top of the file).
  double weight_sum = 0.0;
  for (const Sample& s : used) weight_sum += s.weight;
  const double mean_weight = weight_sum / static_cast<double>(used.size());
  if (!(mean_weight > 0.0) || !std::isfinite(mean_weight)) {
    result.status = FitStatus::kNonFiniteInput;
    return result;
  }
  for (Sample& s : used) s.weight /= mean_weight;

  const Geometry g = geometry(used);
  const double tol = options.degenerate_tolerance;
  const double rms_spread_mm = g.spread(0) / std::sqrt(g.w_sum);
  if (!(rms_spread_mm > tol * (1.0 + g.F_mean.norm())) || !(g.spread(1) > tol * g.spread(0))) {
    result.status = FitStatus::kDegenerateSamples;
    return result;
  }

  // the converged run of lowest cost; failing that, the capped run of lowest cost, else a failure.
  std::optional<Run> best;
  std::vector<Run> converged;
  auto rank = [](const Run& r) {
    return r.status == FitStatus::kConverged ? 0 : r.status == FitStatus::kMaxIterations ? 1 : 2;
  };
  for (const CameraParams& start : start_values(used, g, tol)) {
    const Run run = gauss_newton(start, used, options);
    if (run.status == FitStatus::kConverged) converged.push_back(run);
    if (!best || rank(run) < rank(*best) || (rank(run) == rank(*best) && run.J < best->J)) {
      best = run;
    }
  }
  if (!best) {  // no start (all pixels identical: the model's scale would be 0)
    result.status = FitStatus::kSingularNormalMatrix;
    return result;
  }
  result.iterations = best->iterations;
  result.status = best->status;
  if (best->status != FitStatus::kConverged && best->status != FitStatus::kMaxIterations) {
    return result;
  }

  // report at the sign-normalised C (flipping C1..C4 flips their rows and columns of (AᵀWA)⁻¹).
  const CameraParams C = normalise_sign(best->C);
  const std::optional<Matrix6d> N_inv =
      inverse(normal_equations(C, used).N, options.singular_rcond);
  if (!N_inv) {
    result.status = FitStatus::kSingularNormalMatrix;
    return result;
  }
  result.C = C;
  result.normal_inverse = *N_inv / mean_weight;  // for W as given
  result.rms_px = fit_rms_px(C, used);           // (8)
  if (best->status != FitStatus::kConverged) return result;

  // What the data can tell (FitOptions): σ², the covariance of C1..C4, the mirror solution.
  const int dof = 2 * static_cast<int>(used.size()) - 6;
  const double sigma2 = std::max(dof > 0 ? best->J / dof : 0.0,
                                 options.noise_floor_px * options.noise_floor_px);
  result.noise_px = std::sqrt(sigma2);
  const double C14 = C.head<4>().norm();
  result.relative_std = std::sqrt(sigma2 * N_inv->topLeftCorner<4, 4>().trace()) / C14;
  for (const Run& other : converged) {
    const bool elsewhere = (normalise_sign(other.C) - C).norm() >
                           options.ambiguity_distance * (1.0 + C.norm());
    if (elsewhere && other.J - best->J < options.ambiguity_chi2 * sigma2)
      result.status = FitStatus::kAmbiguous;
  }
  if (result.status == FitStatus::kConverged && !(result.relative_std <= options.max_relative_std))
    result.status = FitStatus::kIllConditioned;
  return result;
}

}  // namespace sm7::vision
