#include "support_synthetic_rig.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace sm7::controller::testing {

namespace {
double quantise(double v, double step) {
  return step > 0.0 ? step * std::round(v / step) : v;
}
}  // namespace

JointSet SyntheticRobot::move_to(const JointSet& command) {
  ++moves_;
  encoders_ = {
      quantise(command.theta1_rad, resolution_rad_), quantise(command.theta2_rad, resolution_rad_),
      quantise(command.d3_mm, resolution_mm_), quantise(command.theta4_rad, resolution_rad_)};
  return encoders_;
}

Eigen::Vector2d PinholeCamera::project(const Eigen::Vector3d& p_WP_mm) const {
  const Eigen::Vector3d p_CP = R_CW * (p_WP_mm - p_WC_mm);
  return {f_px * p_CP.x() / p_CP.z() + cx_px, f_px * p_CP.y() / p_CP.z() + cy_px};
}

bool PinholeCamera::in_image(const Eigen::Vector2d& px) const {
  return px.x() >= -0.5 && px.y() >= -0.5 && px.x() <= width - 0.5 && px.y() <= height - 0.5;
}

PinholeCamera look_at(const Eigen::Vector3d& p_WC_mm, const Eigen::Vector3d& look_at_mm,
                      double f_px) {
  const Eigen::Vector3d z = (look_at_mm - p_WC_mm).normalized();             // forward
  const Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ()).normalized();  // right
  const Eigen::Vector3d y = z.cross(x);                                      // down in the image
  PinholeCamera cam;
  cam.R_CW.row(0) = x.transpose();
  cam.R_CW.row(1) = y.transpose();
  cam.R_CW.row(2) = z.transpose();
  cam.p_WC_mm = p_WC_mm;
  cam.f_px = f_px;
  return cam;
}

std::vector<PinholeCamera> default_pinhole_cameras() {
  // (distance mm, azimuth deg about +x, elevation deg) around the workspace centre, in front of
  // the robot (its reach direction is +x).
  const double deg = std::numbers::pi / 180.0;
  const double spec[3][3] = {{2000.0, -40.0, 25.0}, {2300.0, 5.0, 35.0}, {2500.0, 45.0, 20.0}};
  std::vector<PinholeCamera> cams;
  for (const auto& s : spec) {
    const double az = s[1] * deg, el = s[2] * deg;
    const Eigen::Vector3d dir(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az),
                              std::sin(el));
    cams.push_back(look_at(kWorkspaceCentreMm + s[0] * dir, kWorkspaceCentreMm));
  }
  return cams;
}

// Equation (3), written out independently of vision/.
Eigen::Vector2d orthographic_project(const vision::CameraParams& C, const Eigen::Vector3d& F) {
  const double c1 = C(0), c2 = C(1), c3 = C(2), c4 = C(3);
  const double C11 = c1 * c1 + c2 * c2 - c3 * c3 - c4 * c4, C12 = 2 * (c2 * c3 + c1 * c4),
               C13 = 2 * (c2 * c4 - c1 * c3);
  const double C21 = 2 * (c2 * c3 - c1 * c4), C22 = c1 * c1 - c2 * c2 + c3 * c3 - c4 * c4,
               C23 = 2 * (c3 * c4 + c1 * c2);
  return {C11 * F.x() + C12 * F.y() + C13 * F.z() + C(4),
          C21 * F.x() + C22 * F.y() + C23 * F.z() + C(5)};
}

vision::CameraParams orthographic_from_pinhole(const PinholeCamera& cam,
                                               const Eigen::Vector3d& centre_mm) {
  // (3) is s times the top two rows of R(q)ᵀ: R(q)ᵀ = R_CW, s = f / depth of the centre.
  const double depth = (cam.R_CW * (centre_mm - cam.p_WC_mm)).z();
  const double s = cam.f_px / depth;
  const Eigen::Quaterniond q(Eigen::Matrix3d(cam.R_CW.transpose()));
  vision::CameraParams C;
  C.head<4>() = std::sqrt(s) * Eigen::Vector4d(q.w(), q.x(), q.y(), q.z());
  C(4) = 0.0;
  C(5) = 0.0;
  C.tail<2>() = cam.project(centre_mm) - orthographic_project(C, centre_mm);
  return C;
}

SyntheticRig::SyntheticRig(const SyntheticRobot& robot,
                           std::vector<vision::CameraParams> orthographic,
                           Eigen::Vector3d target_mm)
    : robot_(robot), ortho_(std::move(orthographic)), target_mm_(std::move(target_mm)) {}

SyntheticRig::SyntheticRig(const SyntheticRobot& robot, std::vector<PinholeCamera> pinhole,
                           Eigen::Vector3d target_mm)
    : robot_(robot), pinhole_(std::move(pinhole)), target_mm_(std::move(target_mm)) {}

int SyntheticRig::camera_count() const {
  return static_cast<int>(ortho_.empty() ? pinhole_.size() : ortho_.size());
}

Eigen::Vector2d SyntheticRig::exact_pixel(int camera, const Eigen::Vector3d& p_mm) const {
  if (!ortho_.empty()) return orthographic_project(ortho_[static_cast<size_t>(camera)], p_mm);
  return pinhole_[static_cast<size_t>(camera)].project(p_mm);
}

Observation SyntheticRig::observe(int camera, const Eigen::Vector3d& p_mm) {
  // The look being taken is looks_.back(): it was knocked when more looks came before it.
  const int before = static_cast<int>(looks_.size()) - 1;
  const auto ortho = knocked_ortho_.find(camera);
  const auto pin = knocked_pinhole_.find(camera);
  Eigen::Vector2d px = exact_pixel(camera, p_mm);
  PinholeCamera cam = pinhole_.empty() ? PinholeCamera{} : pinhole_[static_cast<size_t>(camera)];
  if (ortho != knocked_ortho_.end() && before >= ortho->second.first) {
    px = orthographic_project(ortho->second.second, p_mm);
  } else if (pin != knocked_pinhole_.end() && before >= pin->second.first) {
    cam = pin->second.second;
    px = cam.project(p_mm);
  }
  if (sigma_px_ > 0.0) {
    const double dx = sigma_px_ * rng_.normal();  // x, then y
    px += Eigen::Vector2d(dx, sigma_px_ * rng_.normal());
  }
  if (ortho_.empty() && !cam.in_image(px)) return std::nullopt;
  return px;
}

std::vector<Observation> SyntheticRig::look(const Look& look) {
  looks_.push_back(look);
  std::vector<Observation> out;
  for (int q = 0; q < camera_count(); ++q) {
    if (look.kind == LookKind::kTarget) {
      out.push_back(observe(q, target_mm_));
      continue;
    }
    const Observation o = observe(q, robot_.tool_mm());  // draw noise even when occluded
    const bool hidden = look.kind == LookKind::kTrajectory && occluded_.count({q, look.index}) > 0;
    out.push_back(hidden ? std::nullopt : o);
  }
  return out;
}

JointSet ik_or_die(const Eigen::Vector3d& p_mm, double tool_yaw_rad, Elbow elbow) {
  const auto q = inverse_kinematics(p_mm, tool_yaw_rad, elbow);
  if (!q) throw std::runtime_error("ik_or_die: no in-limit IK solution");
  return *q;
}

}  // namespace sm7::controller::testing
