// Cameras of two image sizes in BOP's multi-sensor layout (docs/datasets.md, "BOP"): a split and a
// camera file per size (train_320x240/, camera_320x240.json, as T-LESS's train_primesense/ and
// camera_primesense.json), each split holding the scenes of that size's cameras. Each scene's
// cam_K is the native labels' K, and every image, depth and mask of a split has its camera file's
// width and height.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include <cstdio>
#include <filesystem>
#include <set>
#include <string>

#include <nlohmann/json.hpp>

#include "support_cli.hpp"

namespace sm7::app {
namespace {

using testing::read_text;
using testing::run_cli;
using testing::ScratchDir;
namespace fs = std::filesystem;
using Json = nlohmann::json;

constexpr int kSamples = 2;

// The paper's three cameras, cam_left and cam_right at 320 x 240, cam_centre at 640 x 480.
const char* kScene = R"(name: two-sizes
cameras:
  - name: cam_left
    position_mm: [2353.2, 837.5, 762.7]
    look_at_mm: [450, -50, 200]
    fovy_deg: 18
    resolution_px: [320, 240]
  - name: cam_centre
    position_mm: [2700.0, -50.0, 1018.9]
    look_at_mm: [450, -50, 200]
    fovy_deg: 18
    resolution_px: [640, 480]
  - name: cam_right
    position_mm: [2307.9, -916.4, 561.5]
    look_at_mm: [450, -50, 200]
    fovy_deg: 18
    resolution_px: [320, 240]
target:
  position_mm: [512.949, -243.686, 132.300]
trajectory:
  start: {theta1_deg: 40, theta2_deg: -95, d3_mm: 40, theta4_deg: 55}
  approach_mm: [512.949, -243.686, 142.3]
)";

std::string id6(int id) {
  char buf[16];
  std::snprintf(buf, sizeof(buf), "%06d", id);
  return buf;
}

Json load(const fs::path& p) {
  return Json::parse(read_text(p));
}

std::set<std::string> entries(const fs::path& dir) {
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.insert(e.path().filename().string());
  return names;
}

TEST(BopSensors, ASplitAndACameraFilePerImageSize) {
  const ScratchDir dir("dataset-bop-sensors");
  const fs::path scene = dir.write("two_sizes.yaml", kScene);
  const fs::path spec = dir.write(
      "spec.yaml", "name: two-sizes\nseed: 5\nsamples: " + std::to_string(kSamples) +
                       "\nscene: " + scene.string() +
                       "\nposes: {mode: joint_limits, theta1_deg: [-20, 60], theta2_deg: [-120, "
                       "0], d3_mm: [0, 150]}\ncameras: {fovy_scale: [0.95, 1.05]}\n");
  const fs::path ds = dir / "ds";
  const auto r = run_cli("dataset '" + spec.string() + "' -o '" + ds.string() + "' --figures none");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const fs::path bop = ds / "bop";
  // No single-sensor camera.json or train/: a camera file and a split per sensor.
  EXPECT_EQ(entries(bop),
            (std::set<std::string>{".sm7-output.json", "camera_320x240.json", "camera_640x480.json",
                                   "dataset_info.md", "models", "train_320x240", "train_640x480"}));
  EXPECT_EQ(entries(bop / "train_320x240"), (std::set<std::string>{id6(0), id6(2)}));
  EXPECT_EQ(entries(bop / "train_640x480"), (std::set<std::string>{id6(1)}));

  const Json first = load(ds / "samples" / id6(0) / "labels.json");
  for (const auto& [sensor, cameras] :
       {std::pair<std::string, std::set<int>>{"320x240", {0, 2}}, {"640x480", {1}}}) {
    // The camera file: the first sample's intrinsics of the sensor's first camera.
    const Json file = load(bop / ("camera_" + sensor + ".json"));
    const Json& cam0 = first.at("cameras").at(*cameras.begin());
    EXPECT_EQ(file.at("fx"), cam0.at("K")[0][0]) << sensor;
    EXPECT_EQ(file.at("fy"), cam0.at("K")[1][1]) << sensor;
    EXPECT_EQ(file.at("cx"), cam0.at("K")[0][2]) << sensor;
    EXPECT_EQ(file.at("cy"), cam0.at("K")[1][2]) << sensor;
    const int width = file.at("width").get<int>(), height = file.at("height").get<int>();
    EXPECT_EQ(std::to_string(width) + "x" + std::to_string(height), sensor);
    for (const int c : cameras) {
      const fs::path scene_dir = bop / ("train_" + sensor) / id6(c);
      const Json scene_camera = load(scene_dir / "scene_camera.json");
      ASSERT_EQ(scene_camera.size(), static_cast<std::size_t>(kSamples)) << scene_dir;
      for (int i = 0; i < kSamples; ++i) {
        const Json cam = load(ds / "samples" / id6(i) / "labels.json").at("cameras").at(c);
        const Json& K = scene_camera.at(std::to_string(i)).at("cam_K");
        for (int k = 0; k < 9; ++k) EXPECT_EQ(K[k], cam.at("K")[k / 3][k % 3]) << c << " " << i;
        for (const std::string& f :
             {"gray/" + id6(i) + ".png", "depth/" + id6(i) + ".png",
              "mask/" + id6(i) + "_000000.png", "mask_visib/" + id6(i) + "_000000.png"}) {
          const cv::Mat m = cv::imread((scene_dir / f).string(), cv::IMREAD_UNCHANGED);
          ASSERT_FALSE(m.empty()) << scene_dir / f;
          EXPECT_EQ(m.cols, width) << scene_dir / f;
          EXPECT_EQ(m.rows, height) << scene_dir / f;
        }
      }
    }
  }
  // dataset_info.md names each sensor's split, camera file and scenes.
  const std::string info = read_text(bop / "dataset_info.md");
  EXPECT_NE(info.find("| 320x240 | train_320x240/ | camera_320x240.json | 320 x 240 | 000000 "
                      "cam_left, 000002 cam_right |"),
            std::string::npos)
      << info;
  EXPECT_NE(info.find("| 640x480 | train_640x480/ | camera_640x480.json | 640 x 480 | 000001 "
                      "cam_centre |"),
            std::string::npos)
      << info;
}

}  // namespace
}  // namespace sm7::app
