#include "app/dataset/bop.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

#include <Eigen/Core>

#include "app/dataset/files.hpp"
#include "app/infra/errors.hpp"
#include "app/infra/staged_output.hpp"
#include "sim/scene_builder.hpp"
#include "sim/scene_spec.hpp"
#include "sim/tag_texture.hpp"

namespace sm7::app {
namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

namespace {

std::string id6(long id) {
  char buf[16];
  std::snprintf(buf, sizeof(buf), "%06ld", id);
  return buf;
}

Eigen::Matrix3d matrix_of(const Json& rows) {
  Eigen::Matrix3d M;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) M(r, c) = rows.at(r).at(c).get<double>();
  return M;
}
Eigen::Vector3d vector_of(const Json& v) {
  return {v.at(0).get<double>(), v.at(1).get<double>(), v.at(2).get<double>()};
}
Json row_major(const Eigen::Matrix3d& M) {
  Json j = Json::array();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) j.push_back(M(r, c));
  return j;
}
Json list3(const Eigen::Vector3d& v) {
  return Json::array({v.x(), v.y(), v.z()});
}

// BOP toolkit's misc.calc_2d_bbox of a mask's pixels: [x_min, y_min, x_max - x_min, y_max - y_min].
Json bop_box(const Json& extent, bool visible) {
  if (!visible || extent.is_null()) return Json::array({-1, -1, -1, -1});
  const int x0 = extent[0], y0 = extent[1], x1 = extent[2], y1 = extent[3];
  return Json::array({x0, y0, x1 - x0, y1 - y0});
}

// The plate as a box of 24 vertices (4 per face, each face its own normal and texture
// coordinates) and 12 triangles. The +z face carries the whole texture (u right, v up, as PLY's
// texture_v counts from the image's bottom row); the other faces a texel of the white border.
std::string plate_ply(const Eigen::Vector3d& size_mm, const std::string& texture_file) {
  const Eigen::Vector3d h = size_mm / 2.0;
  struct Face {
    Eigen::Vector3d n, u, v;  // normal, and the face's in-plane axes (u x v = n)
  };
  const Face faces[6] = {{{0, 0, 1}, {1, 0, 0}, {0, 1, 0}}, {{0, 0, -1}, {-1, 0, 0}, {0, 1, 0}},
                         {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, {{-1, 0, 0}, {0, -1, 0}, {0, 0, 1}},
                         {{0, 1, 0}, {0, 0, 1}, {1, 0, 0}}, {{0, -1, 0}, {0, 0, -1}, {1, 0, 0}}};
  const double corner[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
  const double border = 0.5 / sim::kTagCells;  // the centre of the bottom-left (white) cell
  std::ostringstream s;
  s << "ply\nformat ascii 1.0\ncomment TextureFile " << texture_file
    << "\nelement vertex 24\nproperty float x\nproperty float y\nproperty float z\n"
       "property float nx\nproperty float ny\nproperty float nz\nproperty float texture_u\n"
       "property float texture_v\nelement face 12\nproperty list uchar int vertex_indices\n"
       "end_header\n";
  char line[256];
  for (int f = 0; f < 6; ++f) {
    for (const auto& c : corner) {
      const Eigen::Vector3d p =
          (faces[f].n + c[0] * faces[f].u + c[1] * faces[f].v).cwiseProduct(h);
      const double tu = f == 0 ? (c[0] + 1) / 2 : border, tv = f == 0 ? (c[1] + 1) / 2 : border;
      std::snprintf(line, sizeof(line), "%.9g %.9g %.9g %g %g %g %.9g %.9g\n", p.x(), p.y(), p.z(),
                    faces[f].n.x(), faces[f].n.y(), faces[f].n.z(), tu, tv);
      s << line;
    }
  }
  for (int f = 0; f < 6; ++f)
    s << "3 " << 4 * f << ' ' << 4 * f + 1 << ' ' << 4 * f + 2 << "\n3 " << 4 * f << ' '
      << 4 * f + 2 << ' ' << 4 * f + 3 << '\n';
  return s.str();
}

std::string size_key(const Json& size) {
  return size.dump();
}

// A BOP sensor: the cameras (their indices, ascending) of one image size.
struct Sensor {
  int width_px = 0, height_px = 0;
  std::vector<std::size_t> cameras;
  std::string name;  // "640x480"
};

// The first sample's cameras grouped by image size (a camera's size is the spec's, the same in
// every sample), in the order of their first camera.
std::vector<Sensor> sensors_of(const Json& first) {
  std::vector<Sensor> sensors;
  const Json& cameras = first.at("cameras");
  for (std::size_t c = 0; c < cameras.size(); ++c) {
    const int w = cameras[c].at("width_px").get<int>(), h = cameras[c].at("height_px").get<int>();
    auto it = std::find_if(sensors.begin(), sensors.end(),
                           [&](const Sensor& s) { return s.width_px == w && s.height_px == h; });
    if (it == sensors.end()) {
      sensors.push_back({w, h, {}, std::to_string(w) + "x" + std::to_string(h)});
      it = sensors.end() - 1;
    }
    it->cameras.push_back(c);
  }
  return sensors;
}

// One sensor: BOP's single-sensor layout (train/, camera.json). Several: its multi-sensor one, as
// T-LESS's: a split and a camera file per sensor (train_640x480/, camera_640x480.json).
std::string split_of(const Sensor& s, std::size_t sensors) {
  return sensors == 1 ? std::string(kBopSplit) : std::string(kBopSplit) + "_" + s.name;
}
std::string camera_file_of(const Sensor& s, std::size_t sensors) {
  return sensors == 1 ? std::string("camera.json") : "camera_" + s.name + ".json";
}

// What bop/dataset_info.md (the BOP datasets' own note file) says of every dataset: the pixel
// convention of cam_K against the toolkit renderer's, and how objects are numbered.
std::string conventions_info() {
  return "# Conventions\n\n"
         "Pixels: cam_K uses OpenCV's convention, the centre of pixel (0, 0) at (0, 0) (a centred "
         "principal point of a 640 x 480 image is cx = 319.5, cy = 239.5), and mask/, mask_visib/ "
         "and scene_gt_info.json are the silhouettes rendered with it. The BOP toolkit's renderer "
         "(bop_toolkit_lib/rendering, the projection it makes from cam_K) puts pixel edges at "
         "integers, the centre of pixel (0, 0) at (0.5, 0.5): its masks, and what calc_gt_info.py "
         "and calc_gt_masks.py compute from them (visib_fract, px_count_*, boxes, mask/, "
         "mask_visib/), come out half a pixel up and to the left of this dataset's. To render "
         "this dataset's silhouettes with the toolkit, give its renderer cx + 0.5 and cy + 0.5 "
         "(the poses and the focal lengths stay).\n\n"
         "Objects: one per tag size (models/obj_OBJ_ID.ply, models_info.json); obj_id is 1 + the "
         "index (im_id) of the first sample with that size, so an object keeps its id when the "
         "dataset grows, and a merged folder's ids are an unsharded run's. (A shard's own folder "
         "holds only its samples: a size it shares with an earlier sample of another shard has "
         "another id there.)\n";
}

// The "Sensors" section of dataset_info.md, when the cameras are of several image sizes.
std::string sensors_info(const Json& first, const std::vector<Sensor>& sensors) {
  if (sensors.size() < 2) return "";
  std::ostringstream s;
  s << "\n# Sensors\n\n"
       "The cameras are of "
    << sensors.size()
    << " image sizes. Each size is a sensor in BOP's multi-sensor layout (as T-LESS's "
       "train_primesense/ and camera_primesense.json): its own split and camera file, named by "
       "its image size, and its cameras the split's scenes (scene_id = the camera's index, as "
       "in a single-sensor dataset). A camera file holds the first sample's intrinsics of the "
       "sensor's first camera (for sensor simulation only, as BOP's camera.json); each image's "
       "own are cam_K in scene_camera.json.\n\n"
       "| sensor | split | camera file | width x height (px) | scenes (scene_id camera) |\n"
       "|---|---|---|---|---|\n";
  for (const Sensor& sensor : sensors) {
    s << "| " << sensor.name << " | " << split_of(sensor, sensors.size()) << "/ | "
      << camera_file_of(sensor, sensors.size()) << " | " << sensor.width_px << " x "
      << sensor.height_px << " |";
    for (std::size_t k = 0; k < sensor.cameras.size(); ++k)
      s << (k ? ", " : " ") << id6(static_cast<long>(sensor.cameras[k])) << ' '
        << first.at("cameras").at(sensor.cameras[k]).at("name").get<std::string>();
    s << " |\n";
  }
  return s.str();
}

// The "Rectified scenes" section of dataset_info.md: which scenes hold a distorted camera's
// rectified view, and that lens's coefficients (a dataset spec does not change a lens, so the first
// sample's are every sample's); empty when no camera is distorted.
std::string rectified_scenes_info(const Json& first) {
  std::ostringstream rows;
  const Json& cameras = first.at("cameras");
  for (std::size_t c = 0; c < cameras.size(); ++c) {
    if (!cameras[c].contains("distortion")) continue;
    const Json& d = cameras[c].at("distortion");
    rows << "| " << id6(static_cast<long>(c)) << " | " << cameras[c].at("name").get<std::string>()
         << " | " << d.at("k1").dump() << ", " << d.at("k2").dump() << ", " << d.at("p1").dump()
         << ", " << d.at("p2").dump() << ", " << d.at("k3").dump() << " |\n";
  }
  if (rows.str().empty()) return "";
  return "\n# Rectified scenes\n\n"
         "BOP's cameras have no distortion terms (cam_K only). The scenes below are of distorted "
         "cameras: their images, masks (mask/, mask_visib/) and depth are rectified, rendered as "
         "an ideal pinhole camera with cam_K and the same image size, so that cam_K is exact for "
         "them; cam_R_m2c and cam_t_m2c do not depend on the lens, and scene_gt_info.json counts "
         "the rectified masks. The lens's own images and labels (pixels through the distortion) "
         "are the dataset's native files: samples/NNNNNN/labels.json, whose camera block holds "
         "`distortion` and, in `rectified`, the files and counts used here.\n\n"
         "| scene_id | camera | distortion k1, k2, p1, p2, k3 (OpenCV's) |\n"
         "|---|---|---|\n" +
         rows.str();
}

}  // namespace

bool has_rectified_view(const sim::CameraSpec& camera) {
  return !camera.distortion.is_zero();
}

std::string bop_image_folder(const std::string& png, const std::string& what) {
  // PNG: 8-byte signature, then the IHDR chunk (length, "IHDR", width, height, bit depth, colour
  // type at byte 25).
  static const std::string kSignature("\x89PNG\r\n\x1a\n", 8);
  if (png.size() > 25 && png.compare(0, 8, kSignature) == 0 && png.compare(12, 4, "IHDR") == 0) {
    if (png[25] == 0) return "gray";
    if (png[25] == 2) return "rgb";
  }
  throw UserError(what + ": expected a grey or RGB PNG image");
}

void write_bop(const fs::path& dir, const std::vector<Json>& labels) {
  // A distorted camera's files are its rectified view (bop.hpp), which its samples must hold.
  for (const Json& L : labels)
    for (const Json& cam : L.at("cameras"))
      if (cam.contains("distortion") && !cam.contains("rectified"))
        throw UserError(
            (dir / sample_dir_name(L.at("index").get<int>()) / kLabelsFile).string() +
            ": camera '" + cam.at("name").get<std::string>() +
            "' is distorted, and BOP's files of a distorted camera are made from its rectified "
            "view: expected a `rectified` block (make the sample again: remove its folder and run "
            "the same dataset command, which resumes)");
  // The folder is the dataset's, whether `dataset` or `dataset-merge` writes it: one marker for both, so
  // a merged folder stays byte-identical to an unsharded run.
  StagedOutput out(dir / kBopDir, "dataset");
  // Objects: one per distinct tag size, obj_id = 1 + the index of the first sample with it, so
  // that a grown dataset keeps its ids (a size seen first at a new index is a new object).
  std::map<std::string, int> obj_of_size;  // size's JSON -> obj_id
  std::map<int, std::vector<double>> size_of_obj;
  for (const Json& L : labels) {
    const Json& size = L.at("tag_model").at("size_mm");
    const int obj_id = L.at("index").get<int>() + 1;
    const auto [it, added] = obj_of_size.emplace(size_key(size), obj_id);
    if (added || obj_id < it->second) {
      size_of_obj.erase(it->second);
      it->second = obj_id;
      size_of_obj[obj_id] = size.get<std::vector<double>>();
    }
  }
  Json models_info = Json::object();
  for (const auto& [obj_id, size] : size_of_obj) {
    const Eigen::Vector3d s(size[0], size[1], size[2]);
    const std::string stem = "obj_" + id6(obj_id);
    // The largest distance between two vertices of a box: its space diagonal.
    models_info[std::to_string(obj_id)] = {
        {"diameter", s.norm()}, {"min_x", -s.x() / 2}, {"min_y", -s.y() / 2}, {"min_z", -s.z() / 2},
        {"size_x", s.x()},      {"size_y", s.y()},     {"size_z", s.z()}};
    out.write_text("models/" + stem + ".ply", plate_ply(s, stem + ".png"));
    out.write_bytes("models/" + stem + ".png",
                    sim::tag36h11_png(sim::kToolTagId, sim::kTagPixelsPerCell));
  }
  out.write_text("models/models_info.json", models_info.dump(2) + "\n");
  if (labels.empty()) {
    out.commit();
    return;
  }

  const Json& first = labels.front();
  const std::vector<Sensor> sensors = sensors_of(first);
  out.write_text("dataset_info.md",
                 conventions_info() + sensors_info(first, sensors) + rectified_scenes_info(first));
  for (const Sensor& sensor : sensors) {
    const Json& cam0 = first.at("cameras").at(sensor.cameras.front());
    const Json& K = cam0.at("K");
    const Json camera = {{"cx", K[0][2]},
                         {"cy", K[1][2]},
                         {"depth_scale", cam0.at("depth_scale_mm")},
                         {"fx", K[0][0]},
                         {"fy", K[1][1]},
                         {"height", cam0.at("height_px")},
                         {"width", cam0.at("width_px")}};
    out.write_text(camera_file_of(sensor, sensors.size()), camera.dump(2) + "\n");
  }

  std::vector<std::pair<std::size_t, const Sensor*>> scenes;  // camera, its sensor
  for (const Sensor& sensor : sensors)
    for (const std::size_t c : sensor.cameras) scenes.emplace_back(c, &sensor);
  for (const auto& [c, sensor] : scenes) {
    const std::string scene =
        split_of(*sensor, sensors.size()) + "/" + id6(static_cast<long>(c)) + "/";
    Json scene_camera = Json::object(), scene_gt = Json::object(), scene_gt_info = Json::object();
    for (const Json& L : labels) {
      const int index = L.at("index").get<int>();
      const std::string im = std::to_string(index);
      const Json& cam = L.at("cameras").at(c);
      if (cam.at("width_px") != sensor->width_px || cam.at("height_px") != sensor->height_px)
        throw UserError((dir / sample_dir_name(index) / kLabelsFile).string() + ": camera '" +
                        cam.at("name").get<std::string>() + "': expected the image size of " +
                        "sample " + first.at("index").dump() + "'s, " + sensor->name);
      const Eigen::Matrix3d R_CW = matrix_of(cam.at("R_CW"));
      const Eigen::Vector3d p_WC = vector_of(cam.at("position_mm"));
      // A timed sample's pose is the tag's at the camera's reference instant (its mask's).
      const Json& model = cam.contains("tag_model") ? cam.at("tag_model") : L.at("tag_model");
      const Eigen::Matrix3d R_WM = matrix_of(model.at("R_WM"));
      const Eigen::Vector3d p_WM = vector_of(model.at("position_mm"));
      Json K = Json::array();
      for (int r = 0; r < 3; ++r)
        for (int k = 0; k < 3; ++k) K.push_back(cam.at("K")[r][k]);
      scene_camera[im] = {{"cam_K", K},
                          {"cam_R_w2c", row_major(R_CW)},
                          {"cam_t_w2c", list3(-(R_CW * p_WC))},
                          {"depth_scale", cam.at("depth_scale_mm")}};
      const auto timing = cam.find("timing");
      if (timing != cam.end())
        for (const char* key : {"exposure_ms", "line_time_us", "latency_ms", "reference_time_ms"})
          scene_camera[im][key] = timing->at(key);
      scene_gt[im] = Json::array({{{"cam_R_m2c", row_major(R_CW * R_WM)},
                                   {"cam_t_m2c", list3(R_CW * (p_WM - p_WC))},
                                   {"obj_id", obj_of_size.at(size_key(model.at("size_mm")))}}});
      // The files and pixel counts of what cam_K describes exactly (bop.hpp).
      const Json& view = cam.contains("rectified") ? cam.at("rectified") : cam;
      const long all = view.at("tag_pixels_unoccluded").get<long>();
      const long visib = view.at("tag_pixels_visible").get<long>();
      const Json& extent = view.at("tag_extent_px");
      scene_gt_info[im] =
          Json::array({{{"bbox_obj", bop_box(extent.at("mask"), visib > 0)},
                        {"bbox_visib", bop_box(extent.at("mask_visib"), visib > 0)},
                        {"px_count_all", all},
                        {"px_count_valid", view.at("tag_pixels_valid_depth")},
                        {"px_count_visib", visib},
                        {"visib_fract",
                         all > 0 ? static_cast<double>(visib) / static_cast<double>(all) : 0.0}}});
      if (timing != cam.end()) {
        scene_gt_info[im][0]["reference_time_ms"] = timing->at("reference_time_ms");
        scene_gt_info[im][0]["blur_px"] = timing->at("blur_px");
      }

      const fs::path sample = dir / sample_dir_name(index);
      const std::string image = read_bytes(sample / view.at("image").get<std::string>());
      const std::string folder =
          bop_image_folder(image, (sample / view.at("image").get<std::string>()).string());
      const std::string name = id6(index) + ".png", mask_name = id6(index) + "_000000.png";
      out.write_text(scene + folder + "/" + name, image);
      out.write_text(scene + "depth/" + name,
                     read_bytes(sample / view.at("depth_image").get<std::string>()));
      out.write_text(scene + "mask/" + mask_name,
                     read_bytes(sample / view.at("mask_image").get<std::string>()));
      out.write_text(scene + "mask_visib/" + mask_name,
                     read_bytes(sample / view.at("mask_visib_image").get<std::string>()));
    }
    out.write_text(scene + "scene_camera.json", scene_camera.dump(2) + "\n");
    out.write_text(scene + "scene_gt.json", scene_gt.dump(2) + "\n");
    out.write_text(scene + "scene_gt_info.json", scene_gt_info.dump(2) + "\n");
  }
  out.commit();
}

}  // namespace sm7::app
