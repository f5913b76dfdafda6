#pragma once
// How the simulator's ground truth is written in every file that holds it (frame.json of `render`,
// labels.json of a dataset sample): one camera block, one point block, written here only.
//
// Camera block: {"name", "image", "width_px", "height_px", "K" (3 x 3 intrinsics, rows, pixels in
// core/gray_image.hpp's convention), "R_CW" (3 x 3, rows: takes world vectors into the camera
// frame, x right, y down, z forward), "position_mm" (the camera's centre in the world), "fovy_deg"
// (as MuJoCo compiled it), and for a distorted camera only "distortion" ({k1, k2, p1, p2, k3},
// OpenCV's)}.
// Point block: {"position_mm", "pixel_px" (its projection through the distortion, or null behind the
// camera), "in_image",
// "visible" (in the image and reached by a MuJoCo ray cast from the camera)}.
#include <string>

#include <Eigen/Core>

#include "app/infra/json_util.hpp"
#include "sim/camera_geometry.hpp"
#include "sim/world.hpp"

namespace sm7::app {

Json camera_json(const sim::World& world, const sim::CameraGeometry& g, int camera,
                 const std::string& image_name);

// Point p_mm on the tag (body tag_body) as camera `camera` sees it.
Json point_json(const sim::World& world, const sim::CameraGeometry& g, int camera,
                const Eigen::Vector3d& p_mm, int tag_body);

// One camera of a rendered frame in the world's current state, as frame.json of `render` holds it
// (and the Python module's ground truth): the camera block, then "P" (the tool tag's centre, the
// tool point) and "tag_corners" (the tool tag's four corners), point blocks.
Json frame_camera_json(const sim::World& world, int camera, const std::string& image_name);

}  // namespace sm7::app
