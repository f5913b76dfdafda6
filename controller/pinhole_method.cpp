#include "controller/pinhole_method.hpp"

#include <cmath>

#include "controller/orthographic_method.hpp"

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

MethodEstimate PinholeMethod::estimate(const MethodInput& input, const EstimationContext& context) {
  // The paper's estimate, for the records along the trajectory and the cameras' model (3).
  std::vector<std::vector<MethodSample>> trajectory(input.samples.size());
  std::vector<std::vector<vision::PointPixel>> grid(input.samples.size());
  for (size_t q = 0; q < input.samples.size(); ++q) {
    for (const MethodSample& s : input.samples[q]) {
      if (s.refinement) {
        grid[q].push_back({s.F_mm, s.pixel_px});
      } else {
        trajectory[q].push_back(s);
        lo_mm_ = lo_mm_.cwiseMin(s.F_mm);
        hi_mm_ = hi_mm_.cwiseMax(s.F_mm);
      }
    }
  }
  OrthographicMethod paper({}, {});
  MethodEstimate e = paper.estimate({trajectory, input.target_px, input.initial}, context);
  // Calibrated once the grid's last look has been taken (this estimate follows it).
  if (!poses_made_ || poses_.empty() || looks_requested_ < poses_.size()) return e;

  // Calibrated: triangulate the target in every camera with a pinhole and a target pixel.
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
  const auto ik = inverse_kinematics(t.F_mm, tool_yaw_of(yaw_from_), elbow_of(yaw_from_),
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

std::optional<JointSet> PinholeMethod::refinement_move(const MethodEstimate& estimate,
                                                       const JointSet& last_command, int round,
                                                       const EstimationContext& context) {
  (void)estimate;
  if (round == 0) {
    yaw_from_ = last_command;
    poses_.clear();
    for (const Eigen::Vector3d& p :
         calibration_grid(lo_mm_, hi_mm_, options_.grid, options_.margin_mm)) {
      if (const auto q = inverse_kinematics(p, tool_yaw_of(last_command), elbow_of(last_command),
                                            context.geometry, context.limits)) {
        poses_.push_back(*q);
      }
    }
    poses_made_ = true;
  }
  if (round >= static_cast<int>(poses_.size())) return std::nullopt;
  looks_requested_ = static_cast<size_t>(round) + 1;
  return poses_[static_cast<size_t>(round)];
}

}  // namespace sm7::controller
