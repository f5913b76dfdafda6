#pragma once
// The uncalibrated methods of camera-space manipulation on the paper's six-parameter model (3)
// (docs/methods.md): `paper` (W = I), `weighted` (samples weighted toward the target, "skewing"),
// `refine` (extra looks near the estimate join the fit), `flattened` (the perspective correction
// "flattening", with refinement looks). One class, three rules, each off by default: with every
// rule off it is the paper's method exactly.
#include <optional>
#include <string>
#include <vector>

#include "controller/estimation_method.hpp"

namespace sm7::controller {

// Skewing: a trajectory sample seen d px from the target's pixel in its camera weighs
// w = 1 + (peak − 1) exp(−d / length_px) in (4)-(5). peak = 1: W = I, the paper.
struct SkewingRule {
  double peak = 1.0;
  double length_px = 30.0;
};

// Refinement looks: after the trajectory, up to `rounds` times, move to the estimate (standoff_mm
// higher, d3 smaller by it), look with every camera, add those samples with weight `weight`,
// refit and re-estimate; stop early once the commanded point moves less than tolerance_mm.
struct RefinementRule {
  int rounds = 0;
  double weight = 1.0;
  double standoff_mm = 0.0;
  double tolerance_mm = 0.001;
};

// Flattening: a perspective camera's pixels rescaled about its stated principal point by Z / Z_t,
// Z the sample's depth and Z_t the target's (the camera's stated distance, else its stated focal
// length over the model's scale), so the orthographic model fits them exactly at the target's
// depth; refit and re-estimate until the estimate moves less than tolerance_mm.
struct FlatteningRule {
  bool enabled = false;
  int max_iterations = 50;
  double tolerance_mm = 1e-6;
};

struct OrthographicMethodOptions {
  SkewingRule skewing;
  RefinementRule refinement;
  FlatteningRule flattening;
};

// W's diagonal for one camera's samples (the skewing rule for trajectory samples, the refinement
// weight for refinement samples); target nullopt: every trajectory sample weighs 1.
std::vector<double> sample_weights(const std::vector<MethodSample>& samples,
                                   const Observation& target_px, const SkewingRule& skewing,
                                   const RefinementRule& refinement);

// The flattened pixel of a sample at F: c + (p − c)(Z_t + r3·(F − F_t)) / Z_t, r3 = the viewing
// direction of the model C (r1 × r2 of its rows), c the principal point.
Eigen::Vector2d flatten_pixel(const vision::CameraParams& C, const Eigen::Vector2d& pixel_px,
                              const Eigen::Vector3d& F_mm, const Eigen::Vector3d& F_target_mm,
                              double target_distance_mm, const Eigen::Vector2d& principal_px);

// The joint estimate (6)-(7) from each camera's fit (4)-(5): every camera with a converged fit and a
// target observation is used; none is estimated with fewer than max(2, min_cameras) of them.
MethodEstimate estimate_from_fits(std::vector<vision::FitResult> fits, const MethodInput& input,
                                  const EstimationContext& context);

// What flattening needs that camera `index` does not state ("cameras[1] ('cam_centre'): ..."), or
// nullopt: the principal point, and the distance to the target or the focal length.
std::optional<std::string> flattening_missing(const CameraKnowledge& camera, std::size_t index);

// Z_t of a camera whose model has scale `scale_px_per_mm`: its stated distance, else its stated
// focal length over the scale (the depth at which the model's scale is the lens's); nullopt when
// it states neither.
std::optional<double> flattening_depth_mm(const CameraKnowledge& camera, double scale_px_per_mm);

class OrthographicMethod : public EstimationMethod {
 public:
  // cameras: what the user states of each camera (flattening needs the principal point, and the
  // distance or the focal length: flattening_missing).
  OrthographicMethod(OrthographicMethodOptions options, std::vector<CameraKnowledge> cameras);
  MethodEstimate estimate(const MethodInput& input, const EstimationContext& context) override;
  std::optional<JointSet> refinement_move(const MethodEstimate& estimate,
                                          const JointSet& last_command, int round,
                                          const EstimationContext& context) override;

 private:
  OrthographicMethodOptions options_;
  std::vector<CameraKnowledge> cameras_;
};

}  // namespace sm7::controller
