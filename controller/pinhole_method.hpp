#pragma once
// The calibrated baseline `pinhole` (docs/methods.md#pinhole), done as a calibrated cell does it:
// each camera is calibrated once from a 3-D grid of tool poses spanning the placement's workspace (the
// box of the trajectory's tool points, widened by margin_mm), each pose a real move and a real look
// by every camera; each camera's full pinhole projection is fitted to them (normalised DLT and
// Gauss-Newton, vision/pinhole_calibration.hpp); the target is triangulated from its pixels in
// every calibrated camera and reached by the SM7's inverse kinematics (controller/sm7_kinematics.hpp).
// The trajectory's samples are not used for the placement (they lie on one curve, which does not
// determine a pinhole); until the grid is seen the per-step estimates are the paper's.
#include <vector>

#include "controller/estimation_method.hpp"
#include "vision/pinhole_calibration.hpp"

namespace sm7::controller {

struct PinholeOptions {
  int grid = 3;             // poses per axis (grid³ poses)
  double margin_mm = 20.0;  // the workspace box beyond the trajectory's, each side
};

// The grid of tool points over the box [lo − margin, hi + margin], `grid` per axis, x fastest.
std::vector<Eigen::Vector3d> calibration_grid(const Eigen::Vector3d& lo_mm,
                                              const Eigen::Vector3d& hi_mm, int grid,
                                              double margin_mm);

class PinholeMethod : public EstimationMethod {
 public:
  explicit PinholeMethod(PinholeOptions options) : options_(options) {}
  MethodEstimate estimate(const MethodInput& input, const EstimationContext& context) override;
  std::optional<JointSet> refinement_move(const MethodEstimate& estimate,
                                          const JointSet& last_command, int round,
                                          const EstimationContext& context) override;
  bool calibration_looks() const override { return true; }

 private:
  PinholeOptions options_;
  Eigen::Vector3d lo_mm_ = Eigen::Vector3d::Constant(1e300);
  Eigen::Vector3d hi_mm_ = Eigen::Vector3d::Constant(-1e300);
  std::vector<JointSet> poses_;  // the grid's in-limit joint sets, made at round 0
  bool poses_made_ = false;
  size_t looks_requested_ = 0;
  JointSet yaw_from_;  // the trajectory's last command: tool yaw and elbow of the grid
};

}  // namespace sm7::controller
