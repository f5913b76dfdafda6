#pragma once
// The vision control loop of the paper (docs/paper.md): move along the trajectory; at each step
// read the encoders, compute F by equation (1), let every camera look at the tool marker, and
// re-fit each camera's six parameters C from its samples (4), (5); record the current estimate of
// the target joints (6), (7). After the last step, command the robot to the estimated target joints
// and read where it went. How samples are weighted, cameras fitted and the target estimated, and
// whether calibration looks come before the task or refinement looks before the final command, is
// the estimation method's (controller/estimation_method.hpp); without one it is the paper's.
//
// One trial's timeline, defined here and nowhere else (docs/methods.md#one-trials-timeline):
//   1. the method's calibration looks (calibrate(): its calibration_moves, each a move and a look);
//   2. the target look (observe(): every camera sees the target marker, before the task moves);
//   3. the trajectory (observe(): each step a move and a look);
//   4. the method's estimate after each step (finish(): replayed from the samples so far), then its
//      refinement looks (each a move, a look and an estimate);
//   5. the placement (finish(): the final command).
// Every look is a controller::Look (controller/look.hpp) handed to the rig, which poses the cameras
// and the obstacles for that moment.
#include <Eigen/Core>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "controller/estimation_method.hpp"
#include "controller/interfaces.hpp"
#include "controller/joint_estimator.hpp"
#include "controller/look.hpp"
#include "controller/sm7_kinematics.hpp"
#include "vision/parameter_estimator.hpp"

namespace sm7::controller {

// A loop that looks while moving (docs/scenarios.md, "A loop that looks while moving"): the robot
// follows the trajectory without stopping (Robot::follow), every camera's frame of step k comes
// with its own time and encoders (CameraRig::frame_times), and each sample's F is (1) of the
// encoders read with its frame, or, compensating, of the robot's reported encoder stream
// interpolated to the sample's mid-exposure time:
//     stamp − latency + row · line_time + exposure / 2,  row: the detected pixel's y.
struct ContinuousMotion {
  double step_time_s = 0.0;  // the setpoint passes step k at k · step_time_s
  bool compensate = false;
  // Per camera, what the user states of its timing (CameraKnowledge::timing), every camera's when
  // compensating; a camera beyond it: all zero.
  std::vector<StatedTiming> timing;
};

struct LoopOptions {
  SM7Geometry geometry;
  JointLimits limits = sm7_joint_limits();
  vision::FitOptions fit;
  JointEstimatorOptions estimator;
  int min_cameras = 2;  // cameras with a valid model (and a target observation) needed for (6), (7)
  // The estimation method (not owned); null: the paper's (W = I, no refinement looks).
  EstimationMethod* method = nullptr;
  // nullopt: the robot settles at every step before the cameras look (the paper's loop).
  std::optional<ContinuousMotion> continuous;
};

enum class LoopStatus {
  kPlaced,                   // the final command was sent; final_* are set
  kEmptyTrajectory,          // nothing to move along; nothing commanded
  kTrajectoryOutsideLimits,  // a step outside the joint limits; nothing commanded
  kNonFiniteEncoders,        // the robot reported NaN/inf; the loop stopped there
  kTooFewCameras,            // < min_cameras valid models with a target observation at the end
  kEstimatorFailed,          // the joint estimator did not converge (see final_estimate->status)
  // The method threw or its process died (set by whoever runs the method, never by the loop):
  // nothing of its trial is kept, the message names the method and how it failed.
  kMethodFailed,
};
const char* to_string(LoopStatus s);

// What one camera did at one step.
struct CameraStep {
  Observation pixel;  // the tool marker; nullopt = missed
  vision::FitStatus fit_status = vision::FitStatus::kTooFewSamples;  // the re-fit after this step
  std::optional<vision::CameraParams> C;                             // set when the fit converged
  double fit_rms_px = 0.0;                                           // (8), when C is set
  int samples = 0;                                                   // samples so far
  // A look while moving: the sample's own F (1) and times (MethodSample); unset for a look of a
  // settled robot, whose samples take the step's F.
  std::optional<Eigen::Vector3d> F_mm;
  std::optional<double> frame_time_s;
  std::optional<double> encoders_time_s;
};

struct StepRecord {
  Look look;  // a calibration look, a trajectory step or a refinement round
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
  // The method's calibration looks before the target look, in order: each one extra move and one
  // frame per camera.
  std::vector<StepRecord> calibration;
  std::vector<StepRecord> steps;
  // The method's refinement looks after the trajectory, in order: each one extra move and one frame
  // per camera.
  std::vector<StepRecord> refinements;
  std::vector<CameraResult> cameras;
  std::optional<JointEstimate> final_estimate;  // the estimate the final command came from
  std::optional<JointSet> final_command;        // θ4 = the last commanded θ4
  std::optional<JointSet> final_encoders;
  std::optional<Eigen::Vector3d> final_mm;  // equation (1) of final_encoders
  bool ok() const { return status == LoopStatus::kPlaced; }
};

// The method's calibration looks, before the target look: what finish() starts its samples with.
struct CalibrationObservations {
  std::vector<StepRecord> looks;                   // in order
  std::vector<std::vector<MethodSample>> samples;  // per camera, in the order taken
  // Set when the calibration could not be made (a pose outside the limits, encoders not finite):
  // the trial stops there, `message` says why.
  std::optional<LoopStatus> stopped;
  std::string message;
};

// The target look and the trajectory's moves and looks, before any estimate: what every method
// starts from.
struct TrajectoryObservations {
  LoopResult result;     // steps (moves, encoders, F, pixels) and cameras (names, target, missing)
  bool stopped = false;  // result.status says why (nothing to estimate from beyond result.steps)
  std::vector<std::vector<MethodSample>> samples;  // per camera
};

class VisionControlLoop {
 public:
  VisionControlLoop(Robot& robot, CameraRig& rig, LoopOptions options = {});

  // The timeline's parts (above), for a caller that runs them apart (app/rig/trial.cpp shares one
  // observe() between methods): calibrate() asks the method for its calibration moves, given the
  // planned trajectory, and makes them (none when the plan would move nothing: observe() says why);
  // observe() makes the target look (or takes target_px, one entry per camera) and the trajectory;
  // finish() replays the method's estimates, makes its refinement looks and places. The robot must
  // be where observe() left it when finish() starts.
  CalibrationObservations calibrate(const std::vector<JointSet>& plan);
  TrajectoryObservations observe(const std::vector<JointSet>& trajectory);
  TrajectoryObservations observe(const std::vector<JointSet>& trajectory,
                                 const std::vector<Observation>& target_px);
  LoopResult finish(const CalibrationObservations& calibration,
                    const TrajectoryObservations& observed);

  // The whole timeline: calibrate, observe (the target look made by the rig), finish.
  LoopResult run(const std::vector<JointSet>& trajectory);
  // The same with the target's pixels given (one entry per camera) instead of the target look.
  LoopResult run(const std::vector<JointSet>& trajectory,
                 const std::vector<Observation>& target_px);

 private:
  // Every camera's frame of `look`, one entry per camera (checked).
  std::vector<Observation> frames(const Look& look);
  // One look with a move: command the robot, read the encoders, F by (1), every camera's pixel of
  // the tool marker (non-finite: not seen). False when the encoders read NaN/inf: then only the
  // move is recorded.
  bool look(const Look& look, const JointSet& command, StepRecord& rec);
  // One look of trajectory step `look` while the robot follows the path: the step's encoders are
  // the reported stream's at t_s (the setpoint passing the step), every camera's pixel comes with
  // its frame's times and its own F (ContinuousMotion). False when the encoders read NaN/inf.
  bool look_moving(const Look& look, const JointSet& command, double t_s, StepRecord& rec);
  // The method's estimate after every trajectory step, from the samples so far (the calibration's
  // first); `samples` ends with every sample of the trajectory.
  void replay(LoopResult& result, const TrajectoryObservations& observed,
              std::vector<std::vector<MethodSample>>& samples);
  // The method's refinement looks after the trajectory; false when the loop stopped (result says
  // why). `estimate` becomes the method's last.
  bool refine(LoopResult& result, std::vector<std::vector<MethodSample>>& samples,
              std::optional<JointEstimate>& estimate);
  // The final command from `estimate`, θ4 held at the trajectory's last.
  void place(LoopResult& result, const std::optional<JointEstimate>& estimate);
  // The cameras' results with their names and the target pixels (non-finite: not seen).
  std::vector<CameraResult> cameras(const std::vector<Observation>& target_px) const;

  Robot& robot_;
  CameraRig& rig_;
  LoopOptions options_;
  std::unique_ptr<EstimationMethod> paper_;  // the method when options_.method is null
  EstimationMethod* method_;                 // options_.method, else paper_
};

// Equation (9): sqrt((ex² + ey² + ez²) / 3), mm, of final − target.
double placement_error_rms_mm(const Eigen::Vector3d& final_mm, const Eigen::Vector3d& target_mm);
// |final − target|, mm.
double placement_error_euclidean_mm(const Eigen::Vector3d& final_mm,
                                    const Eigen::Vector3d& target_mm);

}  // namespace sm7::controller
