#include "sim/camera_geometry.hpp"

#include "core/units.hpp"

#include <cmath>

#include "sim/lens_distortion.hpp"
#include "sim/render_plan.hpp"
#include "sim/units.hpp"

namespace sm7::sim {

Eigen::Matrix3d CameraGeometry::K() const {
  Eigen::Matrix3d k;
  k << fx_px, 0.0, cx_px, 0.0, fy_px, cy_px, 0.0, 0.0, 1.0;
  return k;
}

std::optional<Eigen::Vector2d> CameraGeometry::project(const Eigen::Vector3d& p_WP_mm) const {
  const Eigen::Vector3d p_C = to_camera(p_WP_mm);
  if (p_C.z() <= 1e-9) return std::nullopt;
  if (!distortion.is_zero()) return lens_project({fx_px, fy_px, cx_px, cy_px}, distortion, p_C);
  return Eigen::Vector2d(cx_px + fx_px * p_C.x() / p_C.z(), cy_px + fy_px * p_C.y() / p_C.z());
}

bool CameraGeometry::in_image(const Eigen::Vector2d& px) const {
  return px.x() >= -0.5 && px.y() >= -0.5 && px.x() <= width_px - 0.5 && px.y() <= height_px - 0.5;
}

bool CameraGeometry::sees(const Eigen::Vector3d& p_WP_mm) const {
  const auto px = project(p_WP_mm);
  return px && in_image(*px);
}

CameraPose stated_pose(const CameraSpec& spec) {
  return {camera_rotation_CW(spec), spec.position_mm};
}

CameraGeometry camera_geometry(const World& world, int camera) {
  const mjModel* m = world.model();
  const mjData* d = world.data();
  const auto& spec = world.spec().cameras.at(camera);
  CameraGeometry g;
  g.name = mj_id2name(m, mjOBJ_CAMERA, camera);
  g.width_px = spec.width_px;
  g.height_px = spec.height_px;
  g.distortion = spec.distortion;
  if (spec.intrinsics) {  // the renderer's own frustum (sim/render_plan.hpp)
    g.fx_px = spec.intrinsics->fx_px, g.fy_px = spec.intrinsics->fy_px;
    g.cx_px = spec.intrinsics->cx_px, g.cy_px = spec.intrinsics->cy_px;
  } else {
    // MuJoCo's perspective frustum spans fovy vertically with square pixels.
    g.fy_px = focal_px_of_fovy(m->cam_fovy[camera], g.height_px);
    g.fx_px = g.fy_px;
    g.cx_px = 0.5 * (g.width_px - 1);
    g.cy_px = 0.5 * (g.height_px - 1);
  }
  // cam_xmat's columns are MuJoCo's camera axes in world; C's axes are (x, −y, −z) of those.
  Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> R_WCmj(d->cam_xmat + 9 * camera);
  g.R_CW.row(0) = R_WCmj.col(0).transpose();
  g.R_CW.row(1) = -R_WCmj.col(1).transpose();
  g.R_CW.row(2) = -R_WCmj.col(2).transpose();
  g.p_WC_mm = m_to_mm(Eigen::Vector3d(d->cam_xpos[3 * camera], d->cam_xpos[3 * camera + 1],
                                      d->cam_xpos[3 * camera + 2]));
  return g;
}

CameraGeometry camera_geometry(const CameraSpec& spec, const CameraPose& pose) {
  CameraGeometry g;
  g.name = spec.name;
  g.width_px = spec.width_px;
  g.height_px = spec.height_px;
  g.distortion = spec.distortion;
  const Intrinsics K = intrinsics_of(spec);
  g.fx_px = K.fx_px, g.fy_px = K.fy_px, g.cx_px = K.cx_px, g.cy_px = K.cy_px;
  g.R_CW = pose.R_CW;
  g.p_WC_mm = pose.p_WC_mm;
  return g;
}

}  // namespace sm7::sim
