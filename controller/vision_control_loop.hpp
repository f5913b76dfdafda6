#pragma once
// The vision control loop of the paper (docs/paper.md): move along the trajectory; at each step
// read the encoders, compute F by equation (1), let every camera look at the tool marker, and
// re-fit each camera's six parameters C from its samples (4), (5); record the current estimate of
// the target joints (6), (7). After the last step, command the robot to the estimated target joints
// and read where it went. How samples are weighted, cameras fitted and the target estimated, and
// whether refinement looks come before the final command, is the estimation method's
// (controller/estimation_method.hpp); without one it is the paper's.
#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "controller/estimation_method.hpp"
#include "controller/interfaces.hpp"
#include "controller/joint_estimator.hpp"
#include "controller/sm7_kinematics.hpp"
#include "vision/parameter_estimator.hpp"

namespace sm7::controller {

struct LoopOptions {
  SM7Geometry geometry;
  JointLimits limits = sm7_joint_limits();
  vision::FitOptions fit;
  JointEstimatorOptions estimator;
  int min_cameras = 2;  // cameras with a valid model (and a target observation) needed for (6), (7)
  // The estimation method (not owned); null: the paper's (W = I, no refinement looks).
  EstimationMethod* method = nullptr;
};

enum class LoopStatus {
  kPlaced,                   // the final command was sent; final_* are set
  kEmptyTrajectory,          // nothing to move along; nothing commanded
  kTrajectoryOutsideLimits,  // a step outside the joint limits; nothing commanded
  kNonFiniteEncoders,        // the robot reported NaN/inf; the loop stopped there
  kTooFewCameras,            // < min_cameras valid models with a target observation at the end
  kEstimatorFailed,          // the joint estimator did not converge (see final_estimate->status)
};
const char* to_string(LoopStatus s);

// What one camera did at one step.
struct CameraStep {
  Observation pixel;  // the tool marker; nullopt = missed
  vision::FitStatus fit_status = vision::FitStatus::kTooFewSamples;  // the re-fit after this step
  std::optional<vision::CameraParams> C;                             // set when the fit converged
  double fit_rms_px = 0.0;                                           // (8), when C is set
  int samples = 0;                                                   // samples so far
};

struct StepRecord {
  int step = 0;
  JointSet commanded;
  JointSet encoders;
  Eigen::Vector3d F_mm = Eigen::Vector3d::Zero();  // equation (1) of the encoders
  std::vector<CameraStep> cameras;
  // The target estimate from the models after this step (nullopt when < min_cameras models).
  std::optional<JointEstimate> target_estimate;
  std::optional<Eigen::Vector3d> target_estimate_mm;  // (1) of the estimate, when it converged
};

struct CameraResult {
  std::string name;
  Observation target_px;           // where this camera saw the target
  vision::FitResult fit;           // the final fit: C, rms (8), samples used
  int samples_used = 0;            // observations collected along the trajectory
  std::vector<int> missing_steps;  // step indices without an observation
  bool valid() const { return fit.ok(); }
};

struct LoopResult {
  LoopStatus status = LoopStatus::kEmptyTrajectory;
  std::string message;
  std::vector<StepRecord> steps;
  // The method's refinement looks after the trajectory, in order (step = trajectory size + round):
  // each one extra move and one frame per camera.
  std::vector<StepRecord> refinements;
  std::vector<CameraResult> cameras;
  std::optional<JointEstimate> final_estimate;  // the estimate the final command came from
  std::optional<JointSet> final_command;        // θ4 = the last commanded θ4
  std::optional<JointSet> final_encoders;
  std::optional<Eigen::Vector3d> final_mm;  // equation (1) of final_encoders
  bool ok() const { return status == LoopStatus::kPlaced; }
};

// The trajectory's moves and looks, before any estimate: what every method starts from.
struct TrajectoryObservations {
  LoopResult result;  // steps (moves, encoders, F, pixels) and cameras (names, target, missing)
  bool stopped = false;  // result.status says why (nothing to estimate from beyond result.steps)
  std::vector<std::vector<MethodSample>> samples;  // per camera
};

class VisionControlLoop {
 public:
  VisionControlLoop(Robot& robot, CameraRig& rig, LoopOptions options = {});

  // The two halves of run(): the trajectory's moves and looks, and then the method's estimates
  // after each step, its refinement looks (through the robot and rig) and the final command. The
  // robot must still be where observe() left it when finish() starts.
  TrajectoryObservations observe(const std::vector<JointSet>& trajectory,
                                 const std::vector<Observation>& target_px);
  LoopResult finish(const TrajectoryObservations& observed);

  // Observes the target first through rig.observe_target(), then runs.
  LoopResult run(const std::vector<JointSet>& trajectory);
  // target_px: where each camera sees the target (one entry per camera).
  LoopResult run(const std::vector<JointSet>& trajectory,
                 const std::vector<Observation>& target_px);

 private:
  Robot& robot_;
  CameraRig& rig_;
  LoopOptions options_;
};

// Equation (9): sqrt((ex² + ey² + ez²) / 3), mm, of final − target.
double placement_error_rms_mm(const Eigen::Vector3d& final_mm, const Eigen::Vector3d& target_mm);
// |final − target|, mm.
double placement_error_euclidean_mm(const Eigen::Vector3d& final_mm,
                                    const Eigen::Vector3d& target_mm);

}  // namespace sm7::controller
