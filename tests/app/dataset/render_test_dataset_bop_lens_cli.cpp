// The BOP files of distorted cameras (docs/datasets.md, "BOP"): a dataset over a scene with two
// distorted cameras (one also with non-square pixels) and a pinhole one, every format. For a
// distorted camera the BOP images, masks and depth are its rectified view: the tag plate's mask
// lies where the plate's box projects with cam_K and no distortion (centroid and box, against a
// projection computed here from scene_gt's pose), the depth on the plane of the tag's face, and
// scene_gt_info counts those masks; the native labels keep the distortion, their corner pixels
// being cv::projectPoints with it. The pinhole camera's BOP files are its native files.
#include <gtest/gtest.h>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "support_cli.hpp"

namespace sm7::app {
namespace {

using testing::read_text;
using testing::run_cli;
using testing::ScratchDir;
namespace fs = std::filesystem;
using Json = nlohmann::json;

// scenes/examples/lens.yaml's cameras with stronger lenses, so that the distortion moves the tag by
// pixels (the test below checks that it does): cam_left calibrated (fx != fy, off-centre principal
// point) with barrel and tangential distortion, cam_right pincushion, cam_centre a pinhole.
const char* kScene = R"(name: lens-strong
cameras:
  - name: cam_left
    position_mm: [2353.2, 837.5, 762.7]
    look_at_mm: [450, -50, 200]
    intrinsics: {fx_px: 1530.0, fy_px: 1510.0, cx_px: 326.4, cy_px: 233.1}
    distortion: {k1: -0.5, k2: 0.2, p1: 0.001, p2: -0.0008}
    resolution_px: [640, 480]
  - name: cam_centre
    position_mm: [2700.0, -50.0, 1018.9]
    look_at_mm: [450, -50, 200]
    fovy_deg: 18
    resolution_px: [640, 480]
  - name: cam_right
    position_mm: [2307.9, -916.4, 561.5]
    look_at_mm: [450, -50, 200]
    fovy_deg: 18
    distortion: {k1: 0.6}
    resolution_px: [640, 480]
target:
  position_mm: [512.949, -243.686, 132.300]
trajectory:
  start: {theta1_deg: 40, theta2_deg: -95, d3_mm: 40, theta4_deg: 55}
  approach_mm: [512.949, -243.686, 142.3]
)";

constexpr int kSamples = 4;
// The rectified mask against the box's projection: a mask is the pixels whose centres the plate
// covers (where the robot's own links do not hide it), so its centroid is the projected polygon's
// area centroid to half a pixel (measured: up to 0.35 px, the same in the native mask against the
// lens's projection), and its first and last pixel within 2 px of the polygon's extent (a sharp
// corner of the polygon covers no pixel centre over its last pixel or so).
constexpr double kCentroidTolPx = 0.5;
constexpr double kBoxTolPx = 2.0;
// The native labels' pixels are cv::projectPoints on the same doubles.
constexpr double kProjectionTolPx = 1e-6;
// Depth: 0.1 mm per unit on a 24-bit depth buffer (as tests/dataset_formats).
constexpr double kDepthTolMm = 0.5;

std::string id6(int id) {
  char buf[16];
  std::snprintf(buf, sizeof(buf), "%06d", id);
  return buf;
}

Json load(const fs::path& p) {
  return Json::parse(read_text(p));
}

cv::Mat read_png(const fs::path& p) {
  const cv::Mat m = cv::imread(p.string(), cv::IMREAD_UNCHANGED);
  EXPECT_FALSE(m.empty()) << p;
  return m;
}

cv::Matx33d matx33(const Json& rows_or_list) {
  cv::Matx33d M;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      M(r, c) = rows_or_list.is_array() && rows_or_list.at(0).is_array()
                    ? rows_or_list.at(r).at(c).get<double>()
                    : rows_or_list.at(3 * r + c).get<double>();
  return M;
}
cv::Vec3d vec3(const Json& j) {
  return {j.at(0).get<double>(), j.at(1).get<double>(), j.at(2).get<double>()};
}

// cv::projectPoints of camera-frame points with K and the coefficients (empty: none).
std::vector<cv::Point2d> project(const std::vector<cv::Point3d>& p_C, const cv::Matx33d& K,
                                 const std::vector<double>& coefficients) {
  std::vector<cv::Point2d> px;
  cv::projectPoints(p_C, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K, coefficients, px);
  return px;
}

// The area centroid and extent of the convex hull of points.
struct Outline {
  cv::Point2d centroid;
  double x0, y0, x1, y1;
};
Outline outline(const std::vector<cv::Point2d>& px) {
  std::vector<cv::Point2f> pts(px.begin(), px.end()), hull;
  cv::convexHull(pts, hull);
  const cv::Moments m = cv::moments(hull);
  Outline o{{m.m10 / m.m00, m.m01 / m.m00}, HUGE_VAL, HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
  for (const auto& p : px)
    o.x0 = std::min(o.x0, p.x), o.y0 = std::min(o.y0, p.y), o.x1 = std::max(o.x1, p.x),
    o.y1 = std::max(o.y1, p.y);
  return o;
}

// A mask's pixels: count, centroid of their indices, BOP's calc_2d_bbox.
struct MaskStats {
  long count = 0;
  cv::Point2d centroid;
  std::vector<int> bbox{-1, -1, -1, -1};
};
MaskStats mask_stats(const cv::Mat& mask) {
  MaskStats s;
  int x0 = mask.cols, y0 = mask.rows, x1 = -1, y1 = -1;
  double sx = 0, sy = 0;
  for (int y = 0; y < mask.rows; ++y)
    for (int x = 0; x < mask.cols; ++x)
      if (mask.at<std::uint8_t>(y, x)) {
        ++s.count, sx += x, sy += y;
        x0 = std::min(x0, x), y0 = std::min(y0, y), x1 = std::max(x1, x), y1 = std::max(y1, y);
      }
  if (s.count) {
    s.centroid = {sx / static_cast<double>(s.count), sy / static_cast<double>(s.count)};
    s.bbox = {x0, y0, x1 - x0, y1 - y0};
  }
  return s;
}

class BopLens : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new ScratchDir("dataset-bop-lens");
    const fs::path scene = dir_->write("lens.yaml", kScene);
    const fs::path spec = dir_->write(
        "spec.yaml",
        "name: bop-lens\nseed: 7\nsamples: " + std::to_string(kSamples) +
            "\nscene: " + scene.string() +
            "\nposes: {mode: joint_limits, theta1_deg: [-20, 60], theta2_deg: [-120, 0], d3_mm: "
            "[0, 150]}\nobstacles: {count: [0, 1], size_mm: [40, 80], distance_mm: [150, 400], "
            "occluded_share: 0.5}\n");
    const auto r = run_cli("dataset '" + spec.string() + "' -o '" + (*dir_ / "ds").string() +
                           "' --figures none");
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  static fs::path ds() { return *dir_ / "ds"; }
  static fs::path sample(int i) { return ds() / "samples" / id6(i); }
  static fs::path scene(int c) { return ds() / "bop" / "train" / id6(c); }
  static ScratchDir* dir_;
};
ScratchDir* BopLens::dir_ = nullptr;

TEST_F(BopLens, NativeLabelsKeepTheDistortion) {
  for (int i = 0; i < kSamples; ++i) {
    const Json L = load(sample(i) / "labels.json");
    for (const Json& cam : L.at("cameras")) {
      const std::string name = cam.at("name");
      const bool distorted = name != "cam_centre";
      ASSERT_EQ(cam.contains("distortion"), distorted) << name;
      ASSERT_EQ(cam.contains("rectified"), distorted) << name;
      std::vector<double> d;
      if (distorted)
        for (const char* k : {"k1", "k2", "p1", "p2", "k3"}) d.push_back(cam["distortion"][k]);
      const cv::Matx33d K = matx33(cam.at("K")), R = matx33(cam.at("R_CW"));
      const cv::Vec3d c = vec3(cam.at("position_mm"));
      for (const Json& corner : cam.at("tag_corners")) {
        const cv::Vec3d p = R * (vec3(corner.at("position_mm")) - c);
        const cv::Point2d px = project({{p[0], p[1], p[2]}}, K, d)[0];
        EXPECT_NEAR(corner["pixel_px"][0].get<double>(), px.x, kProjectionTolPx) << name << i;
        EXPECT_NEAR(corner["pixel_px"][1].get<double>(), px.y, kProjectionTolPx) << name << i;
      }
      // The native image is the sensor's, not the rectified one.
      if (distorted) {
        EXPECT_NE(read_text(sample(i) / cam.at("image").get<std::string>()),
                  read_text(sample(i) / cam.at("rectified").at("image").get<std::string>()));
      }
    }
  }
}

TEST_F(BopLens, BopMasksAndDepthAreTheRectifiedView) {
  const Json info = load(ds() / "bop" / "models" / "models_info.json").at("1");
  const double hx = info["size_x"].get<double>() / 2, hy = info["size_y"].get<double>() / 2,
               hz = info["size_z"].get<double>() / 2;
  double max_shift_px = 0.0;  // how far the distortion moves the mask: the test's power
  int checked = 0;
  for (const int c : {0, 2}) {  // cam_left, cam_right
    const Json scene_camera = load(scene(c) / "scene_camera.json");
    const Json scene_gt = load(scene(c) / "scene_gt.json");
    for (int i = 0; i < kSamples; ++i) {
      const std::string im = std::to_string(i);
      const Json cam = load(sample(i) / "labels.json").at("cameras").at(c);
      const cv::Matx33d K = matx33(scene_camera.at(im).at("cam_K"));
      const cv::Matx33d R = matx33(scene_gt.at(im).at(0).at("cam_R_m2c"));
      const cv::Vec3d t = vec3(scene_gt.at(im).at(0).at("cam_t_m2c"));
      std::vector<cv::Point3d> box;
      for (const double x : {-hx, hx})
        for (const double y : {-hy, hy})
          for (const double z : {-hz, hz}) {
            const cv::Vec3d p = R * cv::Vec3d(x, y, z) + t;
            box.emplace_back(p[0], p[1], p[2]);
          }
      std::vector<double> d;
      for (const char* k : {"k1", "k2", "p1", "p2", "k3"}) d.push_back(cam["distortion"][k]);
      const Outline ideal = outline(project(box, K, {}));
      const Outline distorted = outline(project(box, K, d));
      max_shift_px = std::max(max_shift_px, cv::norm(ideal.centroid - distorted.centroid));

      const cv::Mat mask = read_png(scene(c) / "mask" / (id6(i) + "_000000.png"));
      const MaskStats m = mask_stats(mask);
      ASSERT_GT(m.count, 0) << c << " " << i;
      EXPECT_LE(cv::norm(m.centroid - ideal.centroid), kCentroidTolPx)
          << "camera " << c << " sample " << i << ": mask centroid " << m.centroid
          << ", the plate projected with cam_K " << ideal.centroid << ", through the lens "
          << distorted.centroid;
      // Where the lens moves the plate by more than the tolerance twice over, the mask is nearer
      // the projection without it.
      if (cv::norm(ideal.centroid - distorted.centroid) > 2 * kCentroidTolPx) {
        EXPECT_LT(cv::norm(m.centroid - ideal.centroid), cv::norm(m.centroid - distorted.centroid))
            << c << " " << i;
      }
      EXPECT_NEAR(m.bbox[0], ideal.x0, kBoxTolPx) << c << " " << i;
      EXPECT_NEAR(m.bbox[1], ideal.y0, kBoxTolPx) << c << " " << i;
      EXPECT_NEAR(m.bbox[0] + m.bbox[2], ideal.x1, kBoxTolPx) << c << " " << i;
      EXPECT_NEAR(m.bbox[1] + m.bbox[3], ideal.y1, kBoxTolPx) << c << " " << i;

      // The depth of the visible face back-projected with cam_K lies on the face's plane (median:
      // the plate's thin sides are in the mask too).
      const cv::Mat visib = read_png(scene(c) / "mask_visib" / (id6(i) + "_000000.png"));
      const cv::Mat depth = read_png(scene(c) / "depth" / (id6(i) + ".png"));
      const double scale = scene_camera.at(im).at("depth_scale").get<double>();
      std::vector<double> off_plane;
      const cv::Matx33d Kinv = K.inv();
      for (int y = 0; y < visib.rows; ++y)
        for (int x = 0; x < visib.cols; ++x)
          if (visib.at<std::uint8_t>(y, x) && depth.at<std::uint16_t>(y, x)) {
            const cv::Vec3d ray = Kinv * cv::Vec3d(x, y, 1.0);
            const cv::Vec3d p_C = ray * (depth.at<std::uint16_t>(y, x) * scale);
            off_plane.push_back(std::abs((R.t() * (p_C - t))[2] - hz));
          }
      if (!off_plane.empty()) {
        std::nth_element(off_plane.begin(), off_plane.begin() + off_plane.size() / 2,
                         off_plane.end());
        EXPECT_LE(off_plane[off_plane.size() / 2], kDepthTolMm) << c << " " << i;
      }
      ++checked;
    }
  }
  EXPECT_EQ(checked, 2 * kSamples);
  // The test can tell the views apart: somewhere the lens moves the plate by more than the
  // tolerance four times over.
  EXPECT_GT(max_shift_px, 4 * kCentroidTolPx);
}

TEST_F(BopLens, GtInfoCountsTheBopMasks) {
  for (int c = 0; c < 3; ++c) {
    const Json gt_info = load(scene(c) / "scene_gt_info.json");
    for (int i = 0; i < kSamples; ++i) {
      const Json& g = gt_info.at(std::to_string(i)).at(0);
      const cv::Mat mask = read_png(scene(c) / "mask" / (id6(i) + "_000000.png"));
      const cv::Mat visib = read_png(scene(c) / "mask_visib" / (id6(i) + "_000000.png"));
      const cv::Mat depth = read_png(scene(c) / "depth" / (id6(i) + ".png"));
      const MaskStats all = mask_stats(mask), vis = mask_stats(visib);
      long valid = 0;
      for (int y = 0; y < mask.rows; ++y)
        for (int x = 0; x < mask.cols; ++x)
          valid += mask.at<std::uint8_t>(y, x) && depth.at<std::uint16_t>(y, x);
      EXPECT_EQ(g.at("px_count_all").get<long>(), all.count) << c << " " << i;
      EXPECT_EQ(g.at("px_count_visib").get<long>(), vis.count) << c << " " << i;
      EXPECT_EQ(g.at("px_count_valid").get<long>(), valid) << c << " " << i;
      EXPECT_DOUBLE_EQ(g.at("visib_fract").get<double>(),
                       all.count ? double(vis.count) / double(all.count) : 0.0);
      if (vis.count) {
        EXPECT_EQ(g.at("bbox_obj").get<std::vector<int>>(), all.bbox) << c << " " << i;
        EXPECT_EQ(g.at("bbox_visib").get<std::vector<int>>(), vis.bbox) << c << " " << i;
      }
    }
  }
}

// Each BOP file is the sample's file of the view cam_K describes exactly: the rectified one for a
// distorted camera, the native one for the pinhole; bop/dataset_info.md names the rectified scenes.
TEST_F(BopLens, BopFilesAreTheSamplesRectifiedOrNativeFiles) {
  for (int c = 0; c < 3; ++c) {
    for (int i = 0; i < kSamples; ++i) {
      const Json cam = load(sample(i) / "labels.json").at("cameras").at(c);
      const Json& view = c == 1 ? cam : cam.at("rectified");
      const std::string name = id6(i) + ".png", mask = id6(i) + "_000000.png";
      for (const auto& [bop, key] : {std::pair<std::string, const char*>{"gray/" + name, "image"},
                                     {"depth/" + name, "depth_image"},
                                     {"mask/" + mask, "mask_image"},
                                     {"mask_visib/" + mask, "mask_visib_image"}})
        EXPECT_EQ(read_text(scene(c) / bop), read_text(sample(i) / view.at(key).get<std::string>()))
            << "camera " << c << " sample " << i << " " << bop;
    }
  }
  const std::string info = read_text(ds() / "bop" / "dataset_info.md");
  EXPECT_NE(info.find("| 000000 | cam_left | -0.5, 0.2, 0.001, -0.0008, 0.0 |"), std::string::npos)
      << info;
  EXPECT_NE(info.find("| 000002 | cam_right | 0.6, 0.0, 0.0, 0.0, 0.0 |"), std::string::npos)
      << info;
  EXPECT_EQ(info.find("cam_centre"), std::string::npos) << info;
}

}  // namespace
}  // namespace sm7::app
