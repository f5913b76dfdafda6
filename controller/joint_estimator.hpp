#pragma once
// Joint-angle estimation, equations (6) and (7) (docs/paper.md): the joint set θ that minimises
//
//   J(θ) = Σ_q w_q [(Xm^q(F(θ); C^q) − Xt^q)² + (Ym^q(F(θ); C^q) − Yt^q)²]
//
// over every camera q with a model C^q and a target observation (Xt^q, Yt^q), by Gauss-Newton,
// θ_{j+1} = θ_j + (BᵀWB)⁻¹BᵀWR. P lies on the θ4 axis, so only θ1, θ2 and d3 are estimated; θ4 is
// held at the caller's value.
#include <optional>
#include <vector>

#include "controller/interfaces.hpp"
#include "controller/sm7_kinematics.hpp"
#include "vision/camera_model.hpp"

namespace sm7::controller {

// A residual above this, px, with no joint limit active means no pose of the arm fits the pixels:
// ~25 mm at ~0.8 px/mm, a target well out of reach; a model error stays below it.
inline constexpr double kUnreachableResidualPx = 20.0;
// The default bound on the residual a solution may leave, px: ~6 mm at ~0.8 px/mm, several times
// what the paper's conditions leave (under 0.5 px rms over the cameras in every condition of
// `sm7sim paper`, region B type 3 included) and far below kUnreachableResidualPx.
inline constexpr double kDefaultMaxResidualPx = 5.0;

enum class JointEstimateStatus {
  kConverged,         // stopping rule met (or no descent left at a vanishing projected gradient),
                      // residual within max_residual_px, inside the limits
  kTooFewCameras,     // fewer than 2 cameras with both a model and a target observation
  kNonFiniteInput,    // NaN/inf in a model, a target pixel, a weight or the initial guess
  kSingularJacobian,  // BᵀWB singular (e.g. the arm straight, θ2 = 0, at the initial guess)
  kMaxIterations,     // iteration cap hit, residual small but the step had not settled
  kOutsideLimits,     // the minimiser lies outside the joint limits (residual large at a bound)
  kUnreachable,       // residual above kUnreachableResidualPx with no limit active: no pose of the
                      // arm fits the pixels
  kDiverged,          // the residual became non-finite
  kStalled,           // the iteration stopped (no descent along (7), or no step left) where the
                      // projected gradient is not small (stall_tolerance_px): not a minimiser
  kResidualAboveBound,  // a minimiser, but a camera's residual exceeds max_residual_px (and is below
                        // kUnreachableResidualPx, with no limit active): the models and the target
                        // pixels disagree by more than the scenario accepts
};
const char* to_string(JointEstimateStatus s);

struct JointEstimatorOptions {
  int max_iterations = 100;
  double step_tolerance = 1e-10;  // stop when |Δθ| <= step_tolerance * (1 + |θ|) (rad and mm mixed)
  // Largest accepted per-camera residual at the solution, px (a scenario's
  // controller.max_residual_px); above it kOutsideLimits, kUnreachable or kResidualAboveBound.
  // Exact cameras leave ~1e-9 px; the orthographic model of a perspective camera 2.0–2.5 m away
  // (f = 1800 px) leaves ~0.4 px when the last samples reach the target and ~12 px when they stop
  // 36 mm short (tests/controller). The default, kDefaultMaxResidualPx, is explained there.
  double max_residual_px = kDefaultMaxResidualPx;
  // A stop (no descent left along (7), or a vanishing step) counts as converged only while the
  // decrease the Gauss-Newton step still predicts on the variables no limit holds, √(gᵀN⁻¹g / Σw)
  // with g = BᵀWR and N = BᵀWB over those variables, is below this (px). At a minimiser rounding
  // and the step rule leave ~1e-8 px or less; above it the iterate is not a minimiser (kStalled).
  double stall_tolerance_px = 1e-6;
  std::vector<double> camera_weights;  // diagonal of W per camera; empty = identity (the paper)
};

struct JointEstimate {
  JointEstimateStatus status = JointEstimateStatus::kTooFewCameras;
  JointSet joints;  // last iterate, inside the limits; θ4 = the initial guess's θ4
  int iterations = 0;
  int cameras_used = 0;
  // Per camera (same indexing as the input): |(Xm, Ym) − (Xt, Yt)| at `joints`, px, equation (8)
  // with n = 1; nullopt for a camera without a model or a target observation.
  std::vector<std::optional<double>> residual_px;
  double residual_rms_px = 0.0;  // over the cameras used
  bool ok() const { return status == JointEstimateStatus::kConverged; }
};

// models[q] and target_px[q] describe camera q (both vectors must have the same size, else
// std::invalid_argument). initial: the current/last joint set; its θ4 is held.
JointEstimate estimate_joints(const std::vector<std::optional<vision::CameraParams>>& models,
                              const std::vector<Observation>& target_px, const JointSet& initial,
                              const JointEstimatorOptions& options = {},
                              const SM7Geometry& geometry = {},
                              const JointLimits& limits = sm7_joint_limits());

}  // namespace sm7::controller
