// A dataset sample's labels against independent computations: the ground-truth pixels against the
// pinhole model rebuilt from the labels' own K, R_CW and camera position (and K against the fovy
// the camera was built with); the visible fraction 1 with no occluder, and 0 with an occluder that
// covers the tag in every camera; keypoint visibility and the occluder list agreeing with them; and
// a sample being a pure function of (spec, index).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include <Eigen/Core>

#include "app/dataset/sample.hpp"
#include "app/scenario/dataset_spec.hpp"
#include "support_cli.hpp"

namespace sm7::app {
namespace {

using testing::ScratchDir;
using Json = nlohmann::ordered_json;

Eigen::Vector3d vec3(const Json& j) {
  return {j[0].get<double>(), j[1].get<double>(), j[2].get<double>()};
}
Eigen::Matrix3d mat3(const Json& j) {
  Eigen::Matrix3d m;
  for (int r = 0; r < 3; ++r) m.row(r) = vec3(j[r]).transpose();
  return m;
}

// Two cameras 10 degrees apart, so that one large sphere in front of the tag hides it from both.
const char* kCloseCameras = R"(cameras:
  - {name: a, position_mm: [2600, 150, 800], look_at_mm: [450, -50, 200], fovy_deg: 18, resolution_px: [640, 480]}
  - {name: b, position_mm: [2600, -250, 800], look_at_mm: [450, -50, 200], fovy_deg: 20, resolution_px: [640, 480]}
target:
  position_mm: [512.949, -243.686, 132.3]
trajectory:
  start: {theta1_deg: 40, theta2_deg: -95, d3_mm: 40, theta4_deg: 55}
  approach_mm: [510, -240, 135]
)";

const char* kPoses =
    "poses: {mode: joint_limits, theta1_deg: [-10, 50], theta2_deg: [-110, -20], d3_mm: [0, 120], "
    "tool_yaw_deg: [-15, 15]}\n";

DatasetSpec spec_with(const ScratchDir& dir, const std::string& obstacles,
                      const std::string& extra = "") {
  dir.write("scene.yaml", kCloseCameras);
  return load_dataset_spec(dir.write("spec.yaml", "seed: 11\nsamples: 3\nscene: scene.yaml\n" +
                                                      std::string(kPoses) + obstacles + extra)
                               .string());
}

TEST(DatasetLabels, GroundTruthPixelsFollowKAndR) {
  const ScratchDir dir("labels-gt");
  const DatasetSpec spec =
      spec_with(dir, "", "cameras: {position_jitter_mm: 30, fovy_scale: [0.9, 1.1]}\n");
  auto detector = make_dataset_detector();
  for (int index = 0; index < 2; ++index) {
    const SampleFiles s = make_sample(spec, index, detector);
    ASSERT_TRUE(s.labels.at("settled").get<bool>());
    for (const Json& cam : s.labels.at("cameras")) {
      SCOPED_TRACE(cam.at("name").get<std::string>());
      const Eigen::Matrix3d K = mat3(cam.at("K"));
      const Eigen::Matrix3d R = mat3(cam.at("R_CW"));
      const Eigen::Vector3d c = vec3(cam.at("position_mm"));
      // K from the camera's field of view: fy = (h / 2) / tan(fovy / 2), principal point at the
      // image centre in the pixel convention ((w - 1) / 2, (h - 1) / 2). 1e-9 px: rounding only.
      const double h = cam.at("height_px").get<double>(), w = cam.at("width_px").get<double>();
      const double fy = 0.5 * h / std::tan(0.5 * cam.at("fovy_deg").get<double>() * M_PI / 180.0);
      EXPECT_NEAR(K(1, 1), fy, 1e-9);
      EXPECT_NEAR(K(0, 0), fy, 1e-9);
      EXPECT_NEAR(K(0, 2), 0.5 * (w - 1), 1e-12);
      EXPECT_NEAR(K(1, 2), 0.5 * (h - 1), 1e-12);
      EXPECT_NEAR((R * R.transpose() - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-12);
      std::vector<Json> points{cam.at("P")};
      for (const Json& corner : cam.at("tag_corners")) points.push_back(corner);
      for (const Json& p : points) {
        const Eigen::Vector3d x = K * (R * (vec3(p.at("position_mm")) - c));
        ASSERT_GT(x.z(), 0.0);
        // 1e-6 px: double rounding through a 2.5 m lever arm.
        EXPECT_NEAR(p.at("pixel_px")[0].get<double>(), x.x() / x.z(), 1e-6);
        EXPECT_NEAR(p.at("pixel_px")[1].get<double>(), x.y() / x.z(), 1e-6);
      }
      // P is the tag's centre: the image of the centre lies on both diagonals of the corners'
      // images. No occluder: the whole tag is visible, every keypoint too, and the detector finds
      // it near the ground truth: measured 0.039-0.062 px over the two samples' cameras
      // (2026-12-21), held to 0.08 px (+30 %, for the sensor noise of other draws).
      EXPECT_EQ(cam.at("visib_fract").get<double>(), 1.0);
      EXPECT_TRUE(cam.at("occluders").empty());
      for (const Json& p : points) EXPECT_TRUE(p.at("visible").get<bool>());
      ASSERT_FALSE(cam.at("detection").is_null());
      std::printf("[labels] sample %d %s: centre error %.4f px\n", index,
                  cam.at("name").get<std::string>().c_str(),
                  cam["detection"]["centre_error_px"].get<double>());
      EXPECT_LT(cam["detection"]["centre_error_px"].get<double>(), 0.08);
      EXPECT_GT(cam.at("tag_pixels_unoccluded").get<long>(), 500);
    }
  }
}

TEST(DatasetLabels, AnOccluderCoveringTheTagInEveryCameraGivesZero) {
  const ScratchDir dir("labels-occ");
  // A 300 mm sphere 250 mm in front of the tag, on one camera's line of sight: the other's passes
  // within 250 sin(10 deg) = 43 mm of its centre, well inside its 150 mm radius.
  const DatasetSpec spec = spec_with(
      dir,
      "obstacles: {count: 1, shapes: [sphere], size_mm: 300, distance_mm: 250, lateral_offset: 0, "
      "occluded_share: 1}\n");
  auto detector = make_dataset_detector();
  for (int index = 0; index < 2; ++index) {
    const SampleFiles s = make_sample(spec, index, detector);
    ASSERT_EQ(s.labels.at("obstacles").size(), 1u);
    EXPECT_EQ(s.labels["obstacles"][0]["role"], "occluder");
    for (const Json& cam : s.labels.at("cameras")) {
      SCOPED_TRACE(cam.at("name").get<std::string>());
      EXPECT_GT(cam.at("tag_pixels_unoccluded").get<long>(), 500);
      EXPECT_EQ(cam.at("tag_pixels_visible").get<long>(), 0);
      EXPECT_EQ(cam.at("visib_fract").get<double>(), 0.0);
      ASSERT_EQ(cam.at("occluders").size(), 1u);
      EXPECT_EQ(cam["occluders"][0]["name"], "dataset_obstacle_0");
      EXPECT_EQ(cam["occluders"][0]["tag_pixels_covered"], cam["tag_pixels_unoccluded"]);
      EXPECT_FALSE(cam.at("P").at("visible").get<bool>());
      for (const Json& corner : cam.at("tag_corners"))
        EXPECT_FALSE(corner.at("visible").get<bool>());
      EXPECT_TRUE(cam.at("detection").is_null());
    }
  }
}

TEST(DatasetLabels, ASampleIsAFunctionOfSpecAndIndex) {
  const ScratchDir dir("labels-det");
  const DatasetSpec spec =
      spec_with(dir,
                "obstacles: {count: [0, 2], shapes: [box, cylinder], size_mm: [40, 100], "
                "distance_mm: [150, 400], "
                "occluded_share: 0.5}\n",
                "lighting: {headlight_scale: [0.6, 1.4]}\nsensor: {read_noise_dn: [0.5, 3]}\n");
  auto detector = make_dataset_detector();
  const SampleFiles a = make_sample(spec, 2, detector);
  make_sample(spec, 0, detector);  // another sample in between changes nothing
  const SampleFiles b = make_sample(spec, 2, detector);
  EXPECT_EQ(a.labels.dump(), b.labels.dump());
  ASSERT_EQ(a.images.size(), b.images.size());
  for (std::size_t i = 0; i < a.images.size(); ++i) EXPECT_EQ(a.images[i], b.images[i]);
  const SampleFiles c = make_sample(spec, 1, detector);
  EXPECT_NE(a.labels.at("joints").dump(), c.labels.at("joints").dump());
}

}  // namespace
}  // namespace sm7::app
