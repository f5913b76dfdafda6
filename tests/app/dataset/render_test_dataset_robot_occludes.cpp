// The robot as the only occluder: a camera high above the tool looks down past the tool's flange
// and the quill, which hide the top of the tag plate (no obstacles). The amodal mask is the plate's
// whole silhouette, against the convex hull of its eight box corners projected with the labels' K,
// R_CW and camera position; the visible fraction is below 1 and every visibility label (native,
// COCO, BOP) says the robot hides the rest. A second camera, level with the tag, sees it whole.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "support_cli.hpp"

namespace sm7::app {
namespace {

using namespace testing;  // run_cli, ScratchDir, read_text
using Json = nlohmann::json;
namespace fs = std::filesystem;

Eigen::Vector3d vec3(const Json& j) {
  return {j[0].get<double>(), j[1].get<double>(), j[2].get<double>()};
}
Eigen::Matrix3d mat3(const Json& j) {
  Eigen::Matrix3d m;
  for (int r = 0; r < 3; ++r) m.row(r) = vec3(j[r]).transpose();
  return m;
}

// Camera `high` is 1.7 m above the floor looking down at about 55 degrees onto the tag's face,
// camera `level` looks at it from its own height. The pose is fixed (every range one number).
const char* kScene = R"(cameras:
  - {name: high, position_mm: [1600, -50, 1800], look_at_mm: [450, -50, 150], fovy_deg: 20, resolution_px: [640, 480]}
  - {name: level, position_mm: [2600, -50, 400], look_at_mm: [450, -50, 150], fovy_deg: 20, resolution_px: [640, 480]}
target:
  position_mm: [512.949, -243.686, 132.3]
trajectory:
  start: {theta1_deg: 40, theta2_deg: -95, d3_mm: 40, theta4_deg: 55}
  approach_mm: [510, -240, 135]
)";
const char* kSpec = R"(name: robot_occludes
seed: 5
samples: 1
scene: scene.yaml
poses: {mode: joint_limits, theta1_deg: 20, theta2_deg: -60, d3_mm: 60, tool_yaw_deg: 0}
)";

cv::Mat read_mask(const fs::path& path) {
  const cv::Mat m = cv::imread(path.string(), cv::IMREAD_UNCHANGED);
  EXPECT_FALSE(m.empty()) << path;
  return m;
}

TEST(DatasetRobotOccludes, AmodalMaskIsTheWholePlateAndTheRobotIsNamed) {
  const ScratchDir dir("robot-occludes");
  dir.write("scene.yaml", kScene);
  const fs::path spec = dir.write("spec.yaml", kSpec), out = dir / "out";
  const CliResult r =
      run_cli("dataset " + spec.string() + " -o " + out.string() + " --figures none");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const fs::path sample = out / "samples" / "000000";
  const Json L = Json::parse(read_text(sample / "labels.json"));
  ASSERT_TRUE(L.at("obstacles").empty());
  const Json annotations = Json::parse(read_text(out / "annotations.json"));

  // The plate: a box of size_mm about position_mm with axes R_WM (labels' tag_model).
  const Json& model = L.at("tag_model");
  const Eigen::Matrix3d R_WM = mat3(model.at("R_WM"));
  const Eigen::Vector3d p_WM = vec3(model.at("position_mm")),
                        half = 0.5 * vec3(model.at("size_mm"));

  const Json& cams = L.at("cameras");
  ASSERT_EQ(cams.size(), 2u);
  for (int c = 0; c < 2; ++c) {
    const Json& cam = cams[c];
    const std::string name = cam.at("name");
    SCOPED_TRACE(name);
    const Eigen::Matrix3d K = mat3(cam.at("K")), R = mat3(cam.at("R_CW"));
    const Eigen::Vector3d p_WC = vec3(cam.at("position_mm"));
    std::vector<cv::Point2f> corners;
    for (int k = 0; k < 8; ++k) {
      const Eigen::Vector3d m(k & 1 ? half.x() : -half.x(), k & 2 ? half.y() : -half.y(),
                              k & 4 ? half.z() : -half.z());
      const Eigen::Vector3d x = K * (R * (p_WM + R_WM * m - p_WC));
      corners.emplace_back(static_cast<float>(x.x() / x.z()), static_cast<float>(x.y() / x.z()));
    }
    std::vector<cv::Point2f> hull;
    cv::convexHull(corners, hull);

    const cv::Mat mask = read_mask(sample / cam.at("mask_image").get<std::string>());
    const cv::Mat visib = read_mask(sample / cam.at("mask_visib_image").get<std::string>());
    // The rasteriser draws a pixel whose centre (i, j) lies inside the silhouette (project
    // convention: pixel centres at integers). A pixel may disagree with the hull only where its
    // centre is within 0.05 px of the outline (float vertices and the frustum's rounding; measured
    // on 2026-12-21: no pixel disagrees in either camera); a pixel inside the hull by more than that
    // and missing from the visible mask is hidden by something.
    const double band_px = 0.05;
    long mask_off = 0, hidden_inside = 0, mask_px = 0, visib_px = 0;
    double worst_px = 0.0;
    for (int y = 0; y < mask.rows; ++y) {
      for (int x = 0; x < mask.cols; ++x) {
        const double d = cv::pointPolygonTest(hull, cv::Point2f(x, y), true);  // > 0 inside
        const bool in_mask = mask.at<std::uint8_t>(y, x) > 0;
        const bool in_visib = visib.at<std::uint8_t>(y, x) > 0;
        mask_px += in_mask, visib_px += in_visib;
        if (in_mask != (d > 0)) worst_px = std::max(worst_px, std::abs(d));
        if (in_mask != (d > 0) && std::abs(d) > band_px) ++mask_off;
        if (!in_visib && d > band_px) ++hidden_inside;
        EXPECT_FALSE(in_visib && !in_mask)
            << "visible but not in the amodal mask: " << x << ", " << y;
      }
    }
    std::printf("[robot] %s: amodal %ld px, visible %ld px, mask vs hull worst %.4f px\n",
                name.c_str(), mask_px, visib_px, worst_px);
    EXPECT_EQ(mask_off, 0);
    EXPECT_EQ(cam.at("tag_pixels_unoccluded").get<long>(), mask_px);
    EXPECT_EQ(cam.at("tag_pixels_visible").get<long>(), visib_px);
    EXPECT_EQ(cam.at("visib_fract").get<double>(),
              static_cast<double>(visib_px) / static_cast<double>(mask_px));

    const Json& ann = annotations.at("annotations").at(c);
    EXPECT_EQ(ann.at("px_count_all").get<long>(), mask_px);
    EXPECT_EQ(ann.at("area").get<long>(), visib_px);
    EXPECT_EQ(ann.at("visib_fract"), cam.at("visib_fract"));
    const Json info = Json::parse(read_text(out / "bop" / "train" / ("00000" + std::to_string(c)) /
                                            "scene_gt_info.json"))
                          .at("0")
                          .at(0);
    EXPECT_EQ(info.at("px_count_all").get<long>(), mask_px);
    EXPECT_EQ(info.at("px_count_visib").get<long>(), visib_px);
    EXPECT_EQ(info.at("visib_fract").get<double>(), cam.at("visib_fract").get<double>());

    if (name == "high") {
      // The flange and the quill hide the plate's top edge: over a hundred pixels well inside the
      // silhouette (142 on 2026-12-21), the robot named as the only occluder of all of them.
      EXPECT_GT(hidden_inside, 50);
      EXPECT_LT(cam.at("visib_fract").get<double>(), 1.0);
      ASSERT_EQ(cam.at("occluders").size(), 1u);
      EXPECT_EQ(cam["occluders"][0]["name"], "robot");
      EXPECT_EQ(cam["occluders"][0]["tag_pixels_covered"].get<long>(), mask_px - visib_px);
      EXPECT_EQ(ann.at("occluders"), Json::array({"robot"}));
    } else {
      EXPECT_EQ(hidden_inside, 0);
      EXPECT_EQ(cam.at("visib_fract").get<double>(), 1.0);
      EXPECT_TRUE(cam.at("occluders").empty());
      EXPECT_TRUE(ann.at("occluders").empty());
    }
  }
}

}  // namespace
}  // namespace sm7::app
