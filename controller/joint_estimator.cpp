#include "controller/joint_estimator.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace sm7::controller {

const char* to_string(JointEstimateStatus s) {
  switch (s) {
    case JointEstimateStatus::kConverged:
      return "converged";
    case JointEstimateStatus::kTooFewCameras:
      return "too_few_cameras";
    case JointEstimateStatus::kNonFiniteInput:
      return "non_finite_input";
    case JointEstimateStatus::kSingularJacobian:
      return "singular_jacobian";
    case JointEstimateStatus::kMaxIterations:
      return "max_iterations";
    case JointEstimateStatus::kOutsideLimits:
      return "outside_limits";
    case JointEstimateStatus::kUnreachable:
      return "unreachable";
    case JointEstimateStatus::kDiverged:
      return "diverged";
    case JointEstimateStatus::kStalled:
      return "stalled";
    case JointEstimateStatus::kResidualAboveBound:
      return "residual_above_bound";
  }
  return "unknown";
}

namespace {

using Vec3 = Eigen::Vector3d;  // the estimated unknowns (θ1, θ2, d3)

struct Term {
  int camera;
  Eigen::Matrix<double, 2, 3> M;  // [C11 C12 C13; C21 C22 C23] of equation (3)
  Eigen::Vector2d offset;         // (C5, C6)
  Eigen::Vector2d target;
  double weight;
};

JointSet to_joints(const Vec3& x, double theta4) {
  return {x(0), x(1), x(2), theta4};
}

Vec3 lower(const JointLimits& l) {
  return {l.theta1_min_rad, l.theta2_min_rad, l.d3_min_mm};
}
Vec3 upper(const JointLimits& l) {
  return {l.theta1_max_rad, l.theta2_max_rad, l.d3_max_mm};
}

// R = target − model for every term, stacked (2 rows per camera).
Eigen::VectorXd residual(const std::vector<Term>& terms, const Vec3& F) {
  Eigen::VectorXd R(2 * static_cast<Eigen::Index>(terms.size()));
  for (size_t k = 0; k < terms.size(); ++k) {
    R.segment<2>(2 * static_cast<Eigen::Index>(k)) =
        terms[k].target - (terms[k].M * F + terms[k].offset);
  }
  return R;
}

double weighted_cost(const std::vector<Term>& terms, const Eigen::VectorXd& R) {
  double c = 0.0;
  for (size_t k = 0; k < terms.size(); ++k) {
    c += terms[k].weight * R.segment<2>(2 * static_cast<Eigen::Index>(k)).squaredNorm();
  }
  return c;
}

}  // namespace

JointEstimate estimate_joints(const std::vector<std::optional<vision::CameraParams>>& models,
                              const std::vector<Observation>& target_px, const JointSet& initial,
                              const JointEstimatorOptions& options, const SM7Geometry& geometry,
                              const JointLimits& limits) {
  if (models.size() != target_px.size()) {
    throw std::invalid_argument("estimate_joints: " + std::to_string(models.size()) +
                                " models but " + std::to_string(target_px.size()) +
                                " target observations");
  }
  if (!options.camera_weights.empty() && options.camera_weights.size() != models.size()) {
    throw std::invalid_argument("estimate_joints: camera_weights has " +
                                std::to_string(options.camera_weights.size()) + " entries for " +
                                std::to_string(models.size()) + " cameras");
  }
  JointEstimate out;
  out.joints = initial;
  out.residual_px.assign(models.size(), std::nullopt);

  const Eigen::Vector4d q0(initial.theta1_rad, initial.theta2_rad, initial.d3_mm,
                           initial.theta4_rad);
  if (!q0.allFinite()) {
    out.status = JointEstimateStatus::kNonFiniteInput;
    return out;
  }
  std::vector<Term> terms;
  for (size_t q = 0; q < models.size(); ++q) {
    if (!models[q] || !target_px[q]) continue;
    const double w = options.camera_weights.empty() ? 1.0 : options.camera_weights[q];
    if (!models[q]->allFinite() || !target_px[q]->allFinite() || !std::isfinite(w) || w < 0.0) {
      out.status = JointEstimateStatus::kNonFiniteInput;
      return out;
    }
    if (w == 0.0) continue;
    terms.push_back({static_cast<int>(q), vision::model_matrix(*models[q]), models[q]->tail<2>(),
                     *target_px[q], w});
  }
  out.cameras_used = static_cast<int>(terms.size());
  if (terms.size() < 2) {
    out.status = JointEstimateStatus::kTooFewCameras;
    return out;
  }

  // P sits on the θ4 axis (Px = Py = 0), so the θ4 column of B is zero: θ4 is held at its commanded
  // value and only x = (θ1, θ2, d3) is estimated. Every iterate is projected into the limits.
  const double theta4 = initial.theta4_rad;
  const Vec3 lo = lower(limits), hi = upper(limits);
  Vec3 x = Vec3(q0.head<3>()).cwiseMax(lo).cwiseMin(hi);
  Eigen::VectorXd W(2 * static_cast<Eigen::Index>(terms.size()));
  for (size_t k = 0; k < terms.size(); ++k) {
    W.segment<2>(2 * static_cast<Eigen::Index>(k)).setConstant(terms[k].weight);
  }

  // B = d(Xm, Ym)/dx stacked over the cameras: M^q times the first three columns of dF/dθ.
  auto jacobian = [&](const Vec3& xv) {
    const Eigen::Matrix<double, 3, 3> JF =
        kinematic_jacobian(to_joints(xv, theta4), geometry).leftCols<3>();
    Eigen::MatrixXd B(2 * static_cast<Eigen::Index>(terms.size()), 3);
    for (size_t k = 0; k < terms.size(); ++k) {
      B.middleRows<2>(2 * static_cast<Eigen::Index>(k)) = terms[k].M * JF;
    }
    return B;
  };
  auto fk = [&](const Vec3& xv) { return forward_kinematics(to_joints(xv, theta4), geometry); };

  // Whether a limit holds variable i at x: it sits on a bound and −∇J ∝ BᵀWR (g) points out.
  auto held = [&](const Vec3& xv, const Vec3& g, int i) {
    const double tol = 1e-9 * (1.0 + std::abs(hi(i)) + std::abs(lo(i)));
    return (xv(i) >= hi(i) - tol && g(i) > 0.0) || (xv(i) <= lo(i) + tol && g(i) < 0.0);
  };
  // At a stop with no descent: the decrease (7) still predicts on the free variables, gᵀN⁻¹g over
  // them, as an rms over the cameras' weights, px. Small at a minimiser (also one on a bound).
  double weight_sum = 0.0;
  for (const Term& t : terms) weight_sum += t.weight;
  auto predicted_rms_px = [&](const Vec3& xv, const Eigen::VectorXd& Rv) {
    const Eigen::MatrixXd B = jacobian(xv);
    const Vec3 g = B.transpose() * W.asDiagonal() * Rv;
    const Eigen::Matrix3d N = B.transpose() * W.asDiagonal() * B;
    std::vector<int> free;
    for (int i = 0; i < 3; ++i)
      if (!held(xv, g, i)) free.push_back(i);
    if (free.empty()) return 0.0;
    Eigen::MatrixXd Nf(free.size(), free.size());
    Eigen::VectorXd gf(free.size());
    for (size_t a = 0; a < free.size(); ++a) {
      gf(a) = g(free[a]);
      for (size_t b = 0; b < free.size(); ++b) Nf(a, b) = N(free[a], free[b]);
    }
    const double decrease = gf.dot(Nf.ldlt().solve(gf));
    return std::sqrt(std::max(0.0, decrease) / weight_sum);
  };

  Eigen::VectorXd R = residual(terms, fk(x));
  double cost = weighted_cost(terms, R);
  bool settled = false, singular = false, stalled = false;
  int it = 0;
  for (; it < options.max_iterations; ++it) {
    if (!std::isfinite(cost)) break;
    const Eigen::MatrixXd B = jacobian(x);
    const Eigen::MatrixXd sqrtWB = W.cwiseSqrt().asDiagonal() * B;
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(sqrtWB);
    const Eigen::Vector3d sv = svd.singularValues();
    if (!(sv(2) > 1e-12 * sv(0))) {
      singular = true;
      break;
    }
    // Equation (7): Δθ = (BᵀWB)⁻¹BᵀWR.
    const Eigen::Matrix3d N = B.transpose() * W.asDiagonal() * B;
    const Vec3 delta = N.ldlt().solve(B.transpose() * W.asDiagonal() * R);
    // Projected step, halved until the cost (6) does not increase: the direction stays (7)'s.
    double alpha = 1.0;
    Vec3 x_new = x;
    Eigen::VectorXd R_new = R;
    double cost_new = cost;
    bool accepted = false;
    for (int h = 0; h < 30; ++h, alpha *= 0.5) {
      x_new = (x + alpha * delta).cwiseMax(lo).cwiseMin(hi);
      R_new = residual(terms, fk(x_new));
      cost_new = weighted_cost(terms, R_new);
      if (std::isfinite(cost_new) && cost_new <= cost) {
        accepted = true;
        break;
      }
    }
    if (!accepted) {  // no descent left along (7): a minimiser to rounding, or a stall
      settled = true;
      break;
    }
    const double step = (x_new - x).norm();
    x = x_new;
    R = R_new;
    cost = cost_new;
    if (step <= options.step_tolerance * (1.0 + x.norm())) {
      settled = true;
      ++it;
      break;
    }
  }
  // Either stopping rule at a point the free variables could still leave downhill is a stall (a
  // step projected into the limits can stop short of the bounded minimiser).
  if (settled && std::isfinite(cost)) stalled = !(predicted_rms_px(x, R) <= options.stall_tolerance_px);
  out.iterations = it;
  out.joints = to_joints(x, theta4);
  if (!std::isfinite(cost) || !x.allFinite()) {
    out.status = JointEstimateStatus::kDiverged;
    return out;
  }

  double worst = 0.0, sum_sq = 0.0;
  for (size_t k = 0; k < terms.size(); ++k) {
    const double e = R.segment<2>(2 * static_cast<Eigen::Index>(k)).norm();
    out.residual_px[static_cast<size_t>(terms[k].camera)] = e;
    worst = std::max(worst, e);
    sum_sq += e * e;
  }
  out.residual_rms_px = std::sqrt(sum_sq / static_cast<double>(terms.size()));

  if (singular && it == 0) {
    out.status = JointEstimateStatus::kSingularJacobian;
  } else if (worst > options.max_residual_px) {
    // Large residual: a limit is active when a variable sits on a bound and the descent direction
    // −∇J ∝ BᵀWR points out of the box there (the minimiser lies outside).
    const Vec3 g = jacobian(x).transpose() * W.asDiagonal() * R;
    bool active = false;
    for (int i = 0; i < 3; ++i) active |= held(x, g, i);
    out.status = active                           ? JointEstimateStatus::kOutsideLimits
                 : worst > kUnreachableResidualPx ? JointEstimateStatus::kUnreachable
                 : stalled                        ? JointEstimateStatus::kStalled
                                                  : JointEstimateStatus::kResidualAboveBound;
  } else if (settled) {
    out.status = stalled ? JointEstimateStatus::kStalled : JointEstimateStatus::kConverged;
  } else if (singular) {
    out.status = JointEstimateStatus::kSingularJacobian;
  } else {
    out.status = JointEstimateStatus::kMaxIterations;
  }
  return out;
}

}  // namespace sm7::controller
