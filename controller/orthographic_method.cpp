#include "controller/orthographic_method.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace sm7::controller {

std::vector<double> sample_weights(const std::vector<MethodSample>& samples,
                                   const Observation& target_px, const SkewingRule& skewing,
                                   const RefinementRule& refinement) {
  std::vector<double> w(samples.size(), 1.0);
  for (size_t i = 0; i < samples.size(); ++i) {
    if (samples[i].look.kind == LookKind::kRefinement) {
      w[i] = refinement.weight;
    } else if (skewing.peak != 1.0 && target_px) {
      const double d = (samples[i].pixel_px - *target_px).norm();
      w[i] = 1.0 + (skewing.peak - 1.0) * std::exp(-d / skewing.length_px);
    }
  }
  return w;
}

Eigen::Vector2d flatten_pixel(const vision::CameraParams& C, const Eigen::Vector2d& pixel_px,
                              const Eigen::Vector3d& F_mm, const Eigen::Vector3d& F_target_mm,
                              double target_distance_mm, const Eigen::Vector2d& principal_px) {
  const Eigen::Matrix<double, 2, 3> M = vision::model_matrix(C);
  // The rows of (3) are s r1 and s r2 of a rotation (x right, y down in the image): r1 × r2 is the
  // direction the camera looks in, along which depth grows.
  const Eigen::Vector3d r3 = M.row(0).transpose().cross(M.row(1).transpose()).normalized();
  const double scale = (target_distance_mm + r3.dot(F_mm - F_target_mm)) / target_distance_mm;
  return principal_px + scale * (pixel_px - principal_px);
}

MethodEstimate estimate_from_fits(std::vector<vision::FitResult> fits, const MethodInput& input,
                                  const EstimationContext& context) {
  const size_t n = fits.size();
  MethodEstimate e;
  e.fits = std::move(fits);
  std::vector<std::optional<vision::CameraParams>> models(n);
  for (size_t q = 0; q < n; ++q) {
    if (!e.fits[q].ok()) continue;
    models[q] = e.fits[q].C;
    if (input.target_px[q]) ++e.usable_cameras;
  }
  if (e.usable_cameras >= std::max(2, context.min_cameras)) {
    e.target = estimate_joints(models, input.target_px, input.initial, context.estimator,
                               context.geometry, context.limits);
  }
  return e;
}

std::optional<std::string> flattening_missing(const CameraKnowledge& camera, std::size_t index) {
  const std::string who = "cameras[" + std::to_string(index) + "] ('" + camera.name + "')";
  if (!camera.principal_px) {
    return who +
           " states no known.principal_px (flattening rescales its pixels about the principal "
           "point; `centre` states the image's centre)";
  }
  if (!camera.distance_mm && !camera.focal_px) {
    return who +
           " states neither known.distance_mm nor a focal length (known.focal_px, or "
           "known.focal_mm with known.pixel_pitch_um): flattening needs the target's depth";
  }
  return std::nullopt;
}

std::optional<double> flattening_depth_mm(const CameraKnowledge& camera, double scale_px_per_mm) {
  if (camera.distance_mm) return camera.distance_mm;
  if (camera.focal_px) return *camera.focal_px / scale_px_per_mm;
  return std::nullopt;
}

namespace {

// Weights, fits (4)-(5) and the joint estimate (6)-(7) from the given pixels.
MethodEstimate fit_and_estimate(const std::vector<std::vector<vision::Sample>>& samples,
                                const MethodInput& input, const EstimationContext& context) {
  std::vector<vision::FitResult> fits(samples.size());
  for (size_t q = 0; q < samples.size(); ++q) {
    if (samples[q].size() >= static_cast<size_t>(vision::kMinFitSamples)) {
      fits[q] = vision::fit_camera(samples[q], context.fit);
    }
  }
  return estimate_from_fits(std::move(fits), input, context);
}

}  // namespace

OrthographicMethod::OrthographicMethod(OrthographicMethodOptions options,
                                       std::vector<CameraKnowledge> cameras)
    : options_(std::move(options)), cameras_(std::move(cameras)) {}

MethodEstimate OrthographicMethod::estimate(const MethodInput& input,
                                            const EstimationContext& context) {
  const size_t n = input.samples.size();
  std::vector<std::vector<vision::Sample>> weighted(n);
  for (size_t q = 0; q < n; ++q) {
    const std::vector<double> w = sample_weights(input.samples[q], input.target_px[q],
                                                 options_.skewing, options_.refinement);
    for (size_t i = 0; i < input.samples[q].size(); ++i) {
      weighted[q].push_back({input.samples[q][i].F_mm, input.samples[q][i].pixel_px, w[i]});
    }
  }
  MethodEstimate e = fit_and_estimate(weighted, input, context);
  const FlatteningRule& flat = options_.flattening;
  if (!flat.enabled) return e;

  // Flattening: each pass rescales the original pixels with the last models and target estimate.
  for (int pass = 0; pass < flat.max_iterations; ++pass) {
    if (!e.target || !e.target->ok()) return e;  // the estimator's status says why
    const Eigen::Vector3d F_t = forward_kinematics(e.target->joints, context.geometry);
    std::vector<std::vector<vision::Sample>> flattened = weighted;
    for (size_t q = 0; q < n; ++q) {
      if (!e.fits[q].ok() || q >= cameras_.size()) continue;
      const vision::CameraParams& C = e.fits[q].C;
      const double scale = vision::model_matrix(C).row(0).norm();  // px per mm
      const std::optional<double> Z_t = flattening_depth_mm(cameras_[q], scale);
      const std::optional<Eigen::Vector2d>& c = cameras_[q].principal_px;
      if (!Z_t || !(*Z_t > 0.0) || !c) continue;  // refused before (flattening_missing)
      for (auto& s : flattened[q]) s.pixel_px = flatten_pixel(C, s.pixel_px, s.F_mm, F_t, *Z_t, *c);
    }
    MethodInput next{input.samples, input.target_px, e.target->joints};
    next.initial.theta4_rad = input.initial.theta4_rad;
    MethodEstimate f = fit_and_estimate(flattened, next, context);
    if (!f.target || !f.target->ok()) return f;
    const double moved = (forward_kinematics(f.target->joints, context.geometry) - F_t).norm();
    e = std::move(f);
    if (moved <= flat.tolerance_mm) return e;
  }
  // Not settled within max_iterations passes: reported as the estimator's iteration cap, and the
  // loop does not place.
  if (e.target) e.target->status = JointEstimateStatus::kMaxIterations;
  return e;
}

std::optional<JointSet> OrthographicMethod::refinement_move(const MethodEstimate& estimate,
                                                            const JointSet& last_command,
                                                            int round,
                                                            const EstimationContext& context) {
  const RefinementRule& r = options_.refinement;
  if (round >= r.rounds || !estimate.target || !estimate.target->ok()) return std::nullopt;
  JointSet command = estimate.target->joints;
  command.theta4_rad = last_command.theta4_rad;
  command.d3_mm = std::max(context.limits.d3_min_mm, command.d3_mm - r.standoff_mm);
  if (round > 0) {
    const double change = (forward_kinematics(command, context.geometry) -
                           forward_kinematics(last_command, context.geometry))
                              .norm();
    if (change < r.tolerance_mm) return std::nullopt;
  }
  return command;
}

}  // namespace sm7::controller
