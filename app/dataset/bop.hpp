#pragma once
// The dataset in BOP's scene-wise format (docs/bop_datasets_format.md of the BOP toolkit), written
// under DIR/bop/ from every complete sample's labels and files (ascending index), so that it depends
// only on the set of samples, not on the shard or the worker that made each:
//
//   bop/camera.json                 the intrinsics of the first sample's first camera, depth_scale
//   bop/models/models_info.json     per object: diameter, min_x/y/z, size_x/y/z (mm)
//   bop/models/obj_000001.ply       the tag plate (ASCII PLY, normals, texture_u/v), and its texture
//   bop/train/<scene_id>/           one BOP scene per camera: scene_id = the camera's index
//     scene_camera.json             per im_id (= the sample's index): cam_K, cam_R_w2c, cam_t_w2c, depth_scale
//     scene_gt.json                 per im_id: [{obj_id, cam_R_m2c, cam_t_m2c}]
//     scene_gt_info.json            per im_id: [{bbox_obj, bbox_visib, px_count_all, px_count_valid,
//                                   px_count_visib, visib_fract}]
//     gray/ (or rgb/)  <im_id>.png  the image (the folder follows the PNG's channels)
//     depth/<im_id>.png             16-bit depth, depth_scale mm per unit, 0 = no depth
//     mask/ and mask_visib/ <im_id>_000000.png   the tag's full and visible masks
//   bop/dataset_info.md             the conventions (pixels against the toolkit renderer's, object
//                                   ids), the sensors when several, the rectified scenes if any
//
// Sensors: the cameras of one image size are one sensor. With one sensor the layout is the above;
// with several it is BOP's multi-sensor one (T-LESS's train_primesense/, camera_primesense.json):
// per sensor, named by its size, a split train_<W>x<H>/ holding its cameras' scenes (scene_id still
// the camera's index) and a camera file camera_<W>x<H>.json (its first camera in the first sample),
// and no camera.json.
//
// Objects: one per distinct tag size (tag_model.size_mm), obj_id = 1 + the index of the first
// sample with that size. A grown dataset (new samples at higher indices) keeps every id, and every
// object's PLY; a merged folder's ids are an unsharded run's.
//
// BOP's cameras have no distortion terms (cam_K only). A distorted camera's BOP files are therefore
// its rectified view, which every sample holds beside the sensor's (labels.json's `rectified`
// block): the images, masks and depth of an ideal pinhole camera with the same K and image size,
// rendered as such (sim::LensImage::kRectified), so that cam_K is exact for them; scene_gt (which
// does not depend on the lens) is the same, scene_gt_info counts the rectified masks.
//
// Rotations are row-major lists of 9, translations in mm, the camera frame OpenCV's, pixels with
// the centre of pixel (0, 0) at (0, 0) (as cam_K), boxes [x, y, w, h] as the BOP toolkit computes
// them (x, y the first pixel's index, w = last - first; [-1, -1, -1, -1] when nothing is visible).
// The toolkit's renderer puts the centre of pixel (0, 0) at (0.5, 0.5): its silhouettes match these
// with cx + 0.5, cy + 0.5 (said in dataset_info.md).
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sim/scene_spec.hpp"

namespace sm7::app {

inline constexpr const char* kBopDir = "bop";
inline constexpr const char* kBopSplit = "train";

// "gray" for a one-channel PNG, "rgb" for a three-channel one; UserError naming `what` otherwise.
std::string bop_image_folder(const std::string& png_bytes, const std::string& what);

// Whether a sample holds a rectified view of the camera beside the sensor's: the distorted ones.
bool has_rectified_view(const sim::CameraSpec& camera);

// Writes DIR/bop/ (through a staging folder: whole or not at all); UserError when a distorted
// camera's sample holds no rectified view.
void write_bop(const std::filesystem::path& dir, const std::vector<nlohmann::ordered_json>& labels);

}  // namespace sm7::app
