#include "controller/pinhole_method.hpp"

#include <cmath>
#include <stdexcept>

namespace sm7::controller {

std::vector<Eigen::Vector3d> calibration_grid(const Eigen::Vector3d& lo_mm,
                                              const Eigen::Vector3d& hi_mm, int grid,
                                              double margin_mm) {
  std::vector<Eigen::Vector3d> points;
  const Eigen::Vector3d lo = lo_mm.array() - margin_mm, hi = hi_mm.array() + margin_mm;
  auto at = [&](int axis, int k) {
    return grid == 1 ? 0.5 * (lo(axis) + hi(axis))
                     : lo(axis) + (hi(axis) - lo(axis)) * k / static_cast<double>(grid - 1);
  };
  for (int z = 0; z < grid; ++z)
    for (int y = 0; y < grid; ++y)
      for (int x = 0; x < grid; ++x) points.emplace_back(at(0, x), at(1, y), at(2, z));
  return points;
}

PinholeMethod::PinholeMethod(PinholeOptions options) : options_(options), paper_({}, {}) {}

std::vector<JointSet> PinholeMethod::calibration_moves(const std::vector<JointSet>& plan,
                                                       const EstimationContext& context) {
  if (plan.empty()) return {};
  yaw_from_ = plan.back();
  Eigen::Vector3d lo = forward_kinematics(plan.front(), context.geometry), hi = lo;
  for (const JointSet& q : plan) {
    const Eigen::Vector3d F = forward_kinematics(q, context.geometry);  // (1) of the command
    lo = lo.cwiseMin(F);
    hi = hi.cwiseMax(F);
  }
  std::vector<JointSet> poses;
  for (const Eigen::Vector3d& p : calibration_grid(lo, hi, options_.grid, options_.margin_mm)) {
    if (const auto q = inverse_kinematics(p, tool_yaw_of(*yaw_from_), elbow_of(*yaw_from_),
                                          context.geometry, context.limits)) {
      poses.push_back(*q);
    }
  }
  return poses;
}

MethodEstimate PinholeMethod::estimate(const MethodInput& input, const EstimationContext& context) {
  if (!yaw_from_) throw std::logic_error("PinholeMethod::estimate before calibration_moves");
  // The paper's estimate of the trajectory's samples: the cameras' models (3) of the records.
  std::vector<std::vector<MethodSample>> trajectory(input.samples.size());
  std::vector<std::vector<vision::PointPixel>> grid(input.samples.size());
  for (size_t q = 0; q < input.samples.size(); ++q) {
    for (const MethodSample& s : input.samples[q]) {
      if (s.look.kind == LookKind::kCalibration) {
        grid[q].push_back({s.F_mm, s.pixel_px});
      } else if (s.look.kind == LookKind::kTrajectory) {
        trajectory[q].push_back(s);
      }
    }
  }
  MethodEstimate e = paper_.estimate({trajectory, input.target_px, input.initial}, context);

  // Calibrated before the task: triangulate the target in every camera with a pinhole and a
  // target pixel.
  JointEstimate j;
  j.joints = input.initial;
  j.residual_px.assign(input.samples.size(), std::nullopt);
  std::vector<vision::ProjectionMatrix> P;
  std::vector<Eigen::Vector2d> pixels;
  std::vector<size_t> cams;
  for (size_t q = 0; q < grid.size(); ++q) {
    if (!input.target_px[q]) continue;
    const vision::PinholeFit fit = vision::fit_pinhole(grid[q]);
    if (!fit.ok()) continue;
    P.push_back(fit.P);
    pixels.push_back(*input.target_px[q]);
    cams.push_back(q);
  }
  j.cameras_used = static_cast<int>(P.size());
  if (P.size() < 2) {
    j.status = JointEstimateStatus::kTooFewCameras;
    e.target = j;
    return e;
  }
  const vision::Triangulation t = vision::triangulate(P, pixels);
  if (!t.ok) {
    j.status = JointEstimateStatus::kDiverged;
    e.target = j;
    return e;
  }
  double sum = 0.0;
  for (size_t k = 0; k < cams.size(); ++k) {
    j.residual_px[cams[k]] = t.residual_px[k];
    sum += t.residual_px[k] * t.residual_px[k];
  }
  j.residual_rms_px = std::sqrt(sum / static_cast<double>(cams.size()));
  const auto ik = inverse_kinematics(t.F_mm, tool_yaw_of(*yaw_from_), elbow_of(*yaw_from_),
                                     context.geometry, context.limits);
  if (!ik) {
    j.status = JointEstimateStatus::kUnreachable;
  } else {
    j.status = JointEstimateStatus::kConverged;
    j.joints = *ik;
  }
  e.target = j;
  return e;
}

}  // namespace sm7::controller
