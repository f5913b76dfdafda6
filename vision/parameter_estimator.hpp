#pragma once
// Parameter estimation, equations (4), (5) and (8) (docs/paper.md): per camera, the six parameters
// C that minimise J(C) = Σ_i w_i [(Xm^i − Xc^i)² + (Ym^i − Yc^i)²] by Gauss-Newton,
// C_{j+1} = C_j + (AᵀWA)⁻¹AᵀWR.
#include <Eigen/Core>
#include <span>
#include <string>
#include <vector>

#include "vision/camera_model.hpp"

namespace sm7::vision {

// One vision sample: the tool point F (mm, from the encoders through the kinematics) and where the
// camera saw it (px). weight is the sample's diagonal entry of W (1 in the paper).
struct Sample {
  Eigen::Vector3d F_mm = Eigen::Vector3d::Zero();
  Eigen::Vector2d pixel_px = Eigen::Vector2d::Zero();
  double weight = 1.0;
};

// Six unknowns, two equations per sample: (5) needs at least this many samples of positive weight.
inline constexpr int kMinFitSamples = 3;

// The tag detector's measured centre noise on the paper's images, σ per axis in px (also the
// default of a scenario's target.projection_noise_px, docs/scenarios.md): the least pixel noise a
// fit assumes.
inline constexpr double kDetectorCentreNoisePx = 0.035;

enum class FitStatus {
  kConverged,          // stopping rule met; C is valid
  kMaxIterations,      // iteration cap hit before the stopping rule; C is the last iterate (finite)
  kTooFewSamples,      // fewer than 3 samples with positive weight (6 unknowns, 2 equations each)
  kDegenerateSamples,  // the F's do not span a plane (all on one line or one point)
  kSingularNormalMatrix,
  kNonFiniteInput,  // a NaN/inf in F, pixel or weight, or a negative weight
  kDiverged,        // the cost or the parameters became non-finite, or no step along the
                    // Gauss-Newton direction lowers the cost although (5) predicts it should
  kIllConditioned,  // converged, but the data cannot determine C against the noise (see below)
  kAmbiguous,       // converged, but a different C (the mirror solution of near-planar samples)
                    // fits the data as well to within the noise
  kInconsistentSamples,  // set by an estimation method, never by fit_camera: no one C explains the
                         // samples within the noise (a camera that moved: controller/changepoint_method.hpp)
};
const char* to_string(FitStatus s);

struct FitOptions {
  int max_iterations = 50;
  double step_tolerance = 1e-12;  // stop when |ΔC| <= step_tolerance * (1 + |C|)
  double cost_tolerance = 1e-15;  // or when the decrease (5) predicts is below this times the cost
                                  // (or below the cost's rounding error)
  // The F's count as collinear when their second principal spread is below this times the first,
  // and as coincident when the first is below this times (1 mm + |mean F|).
  double degenerate_tolerance = 1e-9;
  // AᵀWA counts as singular when, scaled to a unit diagonal, its smallest eigenvalue is below this
  // times its largest (a parameter 10⁶ times worse determined than the best one, after units).
  double singular_rcond = 1e-12;
  // What the fit can know. At the solution the covariance of C is σ² (AᵀWA)⁻¹ (W scaled to a mean
  // weight of 1, so that W's scale changes nothing), σ² per axis the larger of the residual's
  // estimate J / (2n − 6) and noise_floor_px² (a noise-free or exactly fitting set still has the
  // detector's noise).
  //  - kIllConditioned when the standard deviation of C1..C4, √(trace of their covariance), exceeds
  //    max_relative_std |C1..C4|. C1..C4 carry the camera's scale and rotation: a 10 % error there
  //    moves a point 170 mm (a trajectory's length) from the samples' centre by ~12 px at the paper's
  //    0.7 px/mm, some 15 mm, an order above the placement error (9) the method reaches; the paper
  //    scene's fits are uncertain by ~0.1 % (tests/integration/test_fit_default_cameras.cpp).
  //  - kAmbiguous when another start converges to a C farther than ambiguity_distance (1 + |C|)
  //    from the best whose cost (4) exceeds the best's by less than ambiguity_chi2 σ²: the two fit
  //    the data equally well, to rounding (a cost of n samples is exact to ~1e-15 n σ²). Planar
  //    samples have such a mirror solution (the top of the .cpp), 3 samples always. Samples off
  //    the plane, even by little, make the mirror cost more, and the data decide (not the scale
  //    of W); how firmly is for σ²(AᵀWA)⁻¹ to say, as above.
  double noise_floor_px = kDetectorCentreNoisePx;
  double max_relative_std = 0.1;
  double ambiguity_distance = 1e-6;
  double ambiguity_chi2 = 1e-6;
};

struct FitResult {
  FitStatus status = FitStatus::kTooFewSamples;
  CameraParams C = CameraParams::Zero();  // sign-normalised; meaningful only when ok()
  double rms_px = 0.0;                    // equation (8) over the samples used
  int iterations = 0;
  int samples_used = 0;
  // (AᵀWA)⁻¹ at the solution (W as given); times σ² it is the covariance of C for pixel noise σ.
  Eigen::Matrix<double, 6, 6> normal_inverse = Eigen::Matrix<double, 6, 6>::Zero();
  // Set for kConverged, kIllConditioned and kAmbiguous: σ per axis as FitOptions assumes it, px,
  // and the standard deviation of C1..C4 over |C1..C4|.
  double noise_px = 0.0;
  double relative_std = 0.0;
  bool ok() const { return status == FitStatus::kConverged; }
  bool converged() const { return status == FitStatus::kConverged; }
};

// Samples with weight 0 are ignored (they count in neither samples_used nor rms_px). The start
// needs no knowledge of the camera: a weighted linear fit projected onto the model (see the .cpp).
FitResult fit_camera(std::span<const Sample> samples, const FitOptions& options = {});

// Equation (8): sqrt(Σ_i (e_x^i² + e_y^i²) / n), unweighted, in pixels.
double fit_rms_px(const CameraParams& C, std::span<const Sample> samples);

}  // namespace sm7::vision
