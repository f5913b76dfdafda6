#pragma once
// The calibrated baseline `pinhole` (docs/methods.md#pinhole), done as a calibrated cell does it:
// before the task each camera is calibrated once from a 3-D grid of tool poses spanning the
// placement's workspace (the box of the planned trajectory's tool points, widened by margin_mm),
// each pose a real move and a real look by every camera, made before the target look
// (calibration_moves); each camera's full pinhole projection is fitted to them (normalised DLT and
// Gauss-Newton, vision/pinhole_calibration.hpp); the target is triangulated from its pixels in
// every calibrated camera and reached by the SM7's inverse kinematics
// (controller/sm7_kinematics.hpp). The trajectory's samples are not used for the placement (they
// lie on one curve, which does not determine a pinhole); the cameras' models (3) it reports are the
// paper's fits of them, for the records.
#include <optional>
#include <vector>

#include "controller/estimation_method.hpp"
#include "controller/orthographic_method.hpp"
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
  explicit PinholeMethod(PinholeOptions options);
  // The grid's in-limit joint sets, at the tool yaw and elbow of the plan's last command.
  std::vector<JointSet> calibration_moves(const std::vector<JointSet>& plan,
                                          const EstimationContext& context) override;
  // The triangulation from the calibration looks' samples (every camera with at least the DLT's
  // six); throws std::logic_error before calibration_moves (it fixes the placement's tool yaw).
  MethodEstimate estimate(const MethodInput& input, const EstimationContext& context) override;

 private:
  PinholeOptions options_;
  OrthographicMethod paper_;          // the cameras' models (3) of the records
  std::optional<JointSet> yaw_from_;  // the plan's last command: tool yaw and elbow
};

}  // namespace sm7::controller
