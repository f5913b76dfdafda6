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

enum class JointEstimateStatus {
  kConverged,         // stopping rule met, residual within max_residual_px, inside the limits
  kTooFewCameras,     // fewer than 2 cameras with both a model and a target observation
  kNonFiniteInput,    // NaN/inf in a model, a target pixel, a weight or the initial guess
  kSingularJacobian,  // BᵀWB singular (e.g. the arm straight, θ2 = 0, at the initial guess)
  kMaxIterations,     // iteration cap hit, residual small but the step had not settled
  kOutsideLimits,     // the minimiser lies outside the joint limits (residual large at a bound)
  kUnreachable,       // residual large with no limit active: no pose of the arm fits the pixels
  kDiverged,          // the residual became non-finite
};
const char* to_string(JointEstimateStatus s);

struct JointEstimatorOptions {
  int max_iterations = 100;
  double step_tolerance = 1e-10;  // stop when |Δθ| <= step_tolerance * (1 + |θ|) (rad and mm mixed)
  // Largest accepted per-camera residual at the solution, px; above it the pixels are inconsistent
  // with any in-limit pose under these models. Exact cameras leave ~1e-9 px; the orthographic model
  // of a perspective camera 2.0–2.5 m away (f = 1800 px) leaves ~0.4 px when the last samples reach
  // the target and ~12 px when they stop 36 mm short (tests/controller). 20 px is ~25 mm at
  // ~0.8 px/mm: a target well out of reach exceeds it, a model error does not.
  double max_residual_px = 20.0;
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
