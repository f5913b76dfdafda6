#pragma once
// A robot and a camera rig without rendering, for the controller tests.
//   SyntheticRobot: the encoders read exactly the command (optionally quantised).
//   SyntheticRig: exact orthographic cameras (pixels = equation (3) of a known C, written out here
//   independently of vision/) or pinhole perspective cameras, optional seeded Gaussian pixel noise
//   occlusions at chosen steps, and a camera knocked after a chosen number of looks (a clock of its
//   own, so a test can check that the loop takes its looks in the timeline's order).
#include <Eigen/Core>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "controller/interfaces.hpp"
#include "controller/sm7_kinematics.hpp"
#include "core/random.hpp"
#include "vision/camera_model.hpp"

namespace sm7::controller::testing {

// The paper's target, Table III.
inline const Eigen::Vector3d kTargetMm{512.949, -243.686, 132.300};
// The middle of the working region the cameras look at.
inline const Eigen::Vector3d kWorkspaceCentreMm{480.0, -50.0, 200.0};

class SyntheticRobot : public Robot {
 public:
  // resolution_rad / resolution_mm > 0 round the encoders to that step (0 = exact).
  explicit SyntheticRobot(double resolution_rad = 0.0, double resolution_mm = 0.0,
                          SM7Geometry g = {})
      : resolution_rad_(resolution_rad), resolution_mm_(resolution_mm), geometry_(g) {}
  JointSet move_to(const JointSet& command) override;
  const JointSet& encoders() const { return encoders_; }
  Eigen::Vector3d tool_mm() const { return forward_kinematics(encoders_, geometry_); }
  int moves() const { return moves_; }

 private:
  double resolution_rad_, resolution_mm_;
  SM7Geometry geometry_;
  JointSet encoders_;
  int moves_ = 0;
};

// A pinhole camera: x right, y down, z forward; the centre of pixel (0, 0) is at (0, 0).
struct PinholeCamera {
  Eigen::Matrix3d R_CW = Eigen::Matrix3d::Identity();  // world (robot base, mm) to camera
  Eigen::Vector3d p_WC_mm = Eigen::Vector3d::Zero();   // camera centre in the world
  double f_px = 1800.0;
  double cx_px = 319.5, cy_px = 239.5;
  int width = 640, height = 480;
  Eigen::Vector2d project(const Eigen::Vector3d& p_WP_mm) const;
  bool in_image(const Eigen::Vector2d& px) const;
};

// A camera at p_WC looking at `look_at_mm` with the world z axis pointing up in the image.
PinholeCamera look_at(const Eigen::Vector3d& p_WC_mm, const Eigen::Vector3d& look_at_mm,
                      double f_px = 1800.0);

// Three cameras 2.0–2.5 m from the workspace centre, spread around the robot's reach direction.
std::vector<PinholeCamera> default_pinhole_cameras();

// Equation (3) written out: the orthographic projection of a known C.
Eigen::Vector2d orthographic_project(const vision::CameraParams& C, const Eigen::Vector3d& F_mm);

// The six-parameter camera closest to a pinhole camera at the workspace centre: its rotation, the
// scale f/Z there, offsets so the centre lands where the pinhole puts it.
vision::CameraParams orthographic_from_pinhole(const PinholeCamera& cam,
                                               const Eigen::Vector3d& centre_mm);

class SyntheticRig : public CameraRig {
 public:
  // Exact orthographic cameras.
  SyntheticRig(const SyntheticRobot& robot, std::vector<vision::CameraParams> orthographic,
               Eigen::Vector3d target_mm = kTargetMm);
  // Perspective cameras.
  SyntheticRig(const SyntheticRobot& robot, std::vector<PinholeCamera> pinhole,
               Eigen::Vector3d target_mm = kTargetMm);

  void set_noise(double sigma_px, unsigned seed) {
    sigma_px_ = sigma_px;
    rng_ = CounterRng(seed);
  }
  // Hidden from `camera` at trajectory step `step`.
  void occlude(int camera, int step) { occluded_.insert({camera, step}); }
  // A knocked tripod, in the rig's own time: after it has taken `looks` looks (whatever the loop
  // calls them), camera q is `after` for every later look. An orthographic rig takes a C, a pinhole
  // rig a PinholeCamera.
  void knock(int camera, int looks, const vision::CameraParams& after) {
    knocked_ortho_[camera] = {looks, after};
  }
  void knock(int camera, int looks, const PinholeCamera& after) {
    knocked_pinhole_[camera] = {looks, after};
  }

  int camera_count() const override;
  std::string camera_name(int camera) const override { return "cam" + std::to_string(camera); }
  std::vector<Observation> look(const Look& look) override;

  // Every look asked for so far, in the order asked.
  const std::vector<Look>& looks() const { return looks_; }
  // The exact (noise-free) pixel of a point in camera q as it stands unknocked.
  Eigen::Vector2d exact_pixel(int camera, const Eigen::Vector3d& p_mm) const;

 private:
  // Camera q's pixel of p_mm as it stands at the look being taken (knocked or not).
  Observation observe(int camera, const Eigen::Vector3d& p_mm);

  const SyntheticRobot& robot_;
  std::vector<vision::CameraParams> ortho_;
  std::vector<PinholeCamera> pinhole_;
  Eigen::Vector3d target_mm_;
  double sigma_px_ = 0.0;
  CounterRng rng_{0};
  std::set<std::pair<int, int>> occluded_;                             // (camera, trajectory step)
  std::map<int, std::pair<int, vision::CameraParams>> knocked_ortho_;  // camera -> (looks, C)
  std::map<int, std::pair<int, PinholeCamera>> knocked_pinhole_;       // camera -> (looks, camera)
  std::vector<Look> looks_;
};

// A joint set that puts P at p_mm (throws std::runtime_error when IK has no in-limit solution).
JointSet ik_or_die(const Eigen::Vector3d& p_mm, double tool_yaw_rad = 0.0,
                   Elbow elbow = Elbow::kNegativeTheta2);

}  // namespace sm7::controller::testing
