#pragma once
// What one trial measured, typed: the loop's outcome, the placement error (9), every camera's final
// fit (8), and per step what each camera detected beside the ground truth (the controller never
// sees the truth; reports and the benchmark do). It stays typed until it crosses a process
// (app/rig/trial_wire.hpp) or becomes a file (app/report/).
#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "controller/joint_estimator.hpp"
#include "controller/sm7_kinematics.hpp"
#include "controller/vision_control_loop.hpp"
#include "vision/camera_model.hpp"
#include "vision/parameter_estimator.hpp"

namespace sm7::app {

// One camera at one step.
struct StepCamera {
  std::optional<Eigen::Vector2d> detected_px;  // the observation (nullopt: no detection)
  std::optional<Eigen::Vector2d> truth_px;     // projection of the tag centre P
  bool truth_visible = false;                  // a ray cast reaches P
  std::optional<Eigen::Vector2d> model_px;     // the final model's (3) pixel for this step's F
  // A look while moving (motion: continuous): the moment truth_px refers to (mid-exposure of the
  // tag centre's row, s on the path's clock) and the centre's blur extent over it, px. Unset for a
  // look of a settled robot, and then in no file.
  std::optional<double> truth_time_s;
  std::optional<double> blur_px;
};

struct TrialStep {
  int step = 0;
  controller::JointSet joints;                        // the encoders after the step's move
  Eigen::Vector3d F_mm = Eigen::Vector3d::Zero();     // (1) of the encoders
  std::optional<Eigen::Vector3d> target_estimate_mm;  // (1) of the estimate (6)-(7) after the step
  std::vector<StepCamera> cameras;
};

// One camera's final model.
struct TrialCamera {
  std::string name;
  vision::FitStatus fit_status = vision::FitStatus::kTooFewSamples;
  std::optional<vision::CameraParams> C;  // sign-normalised, when the fit converged
  std::optional<double> fit_rms_px;       // (8), when the fit converged
  int fit_iterations = 0;
  int samples_used = 0;
  std::vector<int> missing_steps;
  std::optional<Eigen::Vector2d> target_px;        // where it saw the target
  std::optional<Eigen::Vector2d> target_truth_px;  // the target's true projection
};

// Where the final move went, when the loop placed.
struct Placement {
  double error_rms_mm = 0.0;                                    // (9)
  double error_euclid_mm = 0.0;                                 // Euclidean
  controller::JointSet final_joints;                            // encoders after the final move
  Eigen::Vector3d final_position_mm = Eigen::Vector3d::Zero();  // (1) of final_joints
  controller::JointSet final_command;
};

struct TargetEstimate {
  controller::JointEstimateStatus status = controller::JointEstimateStatus::kTooFewCameras;
  double residual_rms_px = 0.0;
};

struct TrialResult {
  std::string method = "paper";  // the estimation method, NAME[:key=value,...]
  int trial = 0;
  std::uint64_t seed = 0;
  controller::LoopStatus status = controller::LoopStatus::kEmptyTrajectory;
  std::string message;
  Eigen::Vector3d target_mm = Eigen::Vector3d::Zero();
  std::optional<Placement> placement;
  std::optional<TargetEstimate> final_estimate;  // the estimate the final command came from
  int unsettled_moves = 0;
  double simulated_time_s = 0.0;
  int extra_moves = 0;   // the method's calibration and refinement moves (physics)
  int extra_frames = 0;  // their frames (renders and detections), every camera
  // Wall time of the method's own work (its estimates, refinement moves and looks, the final
  // move), s. A timing: never in a result file other than timing.json.
  double method_wall_s = 0.0;
  std::vector<TrialCamera> cameras;
  std::vector<TrialStep> steps;
};

}  // namespace sm7::app
