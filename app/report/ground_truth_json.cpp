#include "app/report/ground_truth_json.hpp"

#include "sim/tag_geometry.hpp"
#include "sim/visibility.hpp"

namespace sm7::app {

Json camera_json(const sim::World& world, const sim::CameraGeometry& g, int camera,
                 const std::string& image_name) {
  Json cam;
  cam["name"] = g.name;
  cam["image"] = image_name;
  cam["width_px"] = g.width_px;
  cam["height_px"] = g.height_px;
  cam["K"] = matrix_json(g.K());
  cam["R_CW"] = matrix_json(g.R_CW);
  cam["position_mm"] = to_json_vec(g.p_WC_mm);
  cam["fovy_deg"] = world.model()->cam_fovy[camera];  // as compiled (scene.xml rounds to 6 digits)
  if (!g.distortion.is_zero()) {  // OpenCV's order and meaning (cv::projectPoints)
    const sim::Distortion& d = g.distortion;
    cam["distortion"] = {{"k1", d.k1}, {"k2", d.k2}, {"p1", d.p1}, {"p2", d.p2}, {"k3", d.k3}};
  }
  return cam;
}

Json point_json(const sim::World& world, const sim::CameraGeometry& g, int camera,
                const Eigen::Vector3d& p_mm, int tag_body) {
  const auto px = g.project(p_mm);
  const bool in_image = px && g.in_image(*px);
  Json j;
  j["position_mm"] = to_json_vec(p_mm);
  j["pixel_px"] = optional_json(px);
  j["in_image"] = in_image;
  j["visible"] = in_image && sim::point_visible(world, camera, p_mm, tag_body);
  return j;
}

Json frame_camera_json(const sim::World& world, int camera, const std::string& image_name) {
  const sim::CameraGeometry g = sim::camera_geometry(world, camera);
  const sim::TagPose tag = sim::tag_pose(world, sim::kToolTagGeom);
  Json cam = camera_json(world, g, camera, image_name);
  cam["P"] = point_json(world, g, camera, tag.centre_mm, tag.body);
  cam["tag_corners"] = Json::array();
  for (const auto& corner : tag.corners_mm)
    cam["tag_corners"].push_back(point_json(world, g, camera, corner, tag.body));
  return cam;
}

}  // namespace sm7::app
