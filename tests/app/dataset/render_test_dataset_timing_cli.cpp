// Timed datasets (the spec's sensor timing keys and `motion`): the images of a moving arm with an
// exposure and a rolling shutter differ from the still ones; each tag point's label is recomputed
// here without the simulator (the controller's forward kinematics of the labelled joint motion, the
// corners carried by the tool's yaw, the labels' own K and pose for the projection) at the time the
// label states, which must be the mid-exposure of the point's own row; an exposure of a still arm
// leaves every pixel as it was; the same seed gives the same files whatever --jobs; COCO and BOP
// carry the labels' timing; a zero timing on the timed path gives the still sample.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "app/dataset/files.hpp"
#include "controller/sm7_kinematics.hpp"
#include "support_cli.hpp"

namespace sm7::app {
namespace {

using namespace testing;  // run_cli, ScratchDir, read_text
namespace fs = std::filesystem;
using Json = nlohmann::json;
constexpr double kPi = 3.14159265358979323846;
constexpr double kRad = kPi / 180.0;

// 320 x 240 and coarse sub-frames and bands keep the renders few; the labels' model is the same.
std::string spec_text(const std::string& timing) {
  return "name: timed\nseed: 5\nsamples: 2\nscene: " + std::string(SM7_SOURCE_DIR) +
         "/scenes/paper/no_obstacle.yaml\n"
         "poses: {mode: joint_limits, theta1_deg: [-20, 60], theta2_deg: [-120, 0], d3_mm: [0, "
         "150]}\n"
         "cameras: {resolution_px: [320, 240]}\n" +
         timing;
}

const std::string kSensor =
    "sensor: {exposure_ms: [6, 10], line_time_us: [30, 60], latency_ms: [20, 40], subframes: 4, "
    "band_rows: 16}\n";
const std::string kMotion =
    "motion: {theta1_deg_per_s: [-120, 120], theta2_deg_per_s: [60, 120], d3_mm_per_s: [-80, 80], "
    "theta4_deg_per_s: [-60, 60]}\n";

Json labels_of(const fs::path& dir, int i) {
  return Json::parse(read_text(dir / sample_dir_name(i) / kLabelsFile));
}

Eigen::Vector3d vec(const Json& v) {
  return {v[0].get<double>(), v[1].get<double>(), v[2]};
}

// Every regular file under dir (relative path -> bytes) but provenance.json (times, the command).
std::map<std::string, std::string> files_of(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file() && e.path().filename() != "provenance.json")
      files[fs::relative(e.path(), dir).string()] = read_text(e.path());
  return files;
}

class DatasetTiming : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new ScratchDir("dataset-timing");
    // One spec file per spec: the runs of one spec differ only in --jobs and their folder.
    const auto make = [](const std::string& name, const std::string& spec_name,
                         const std::string& keys, const char* jobs) {
      const auto r = run_cli(
          "dataset " + testing::single_quoted(dir_->write(spec_name + ".yaml", spec_text(keys))) +
          " -o " + testing::single_quoted(*dir_ / name) + " --jobs " + jobs);
      ASSERT_EQ(r.exit_code, 0) << name << ": " << r.err;
    };
    make("timed", "timed", kSensor + kMotion, "2");
    make("timed_one_job", "timed", kSensor + kMotion, "1");
    make("still", "still", "", "2");
    make("exposed_still_arm", "exposed_still_arm", kSensor, "2");
    make("instantaneous", "instantaneous",
         "sensor: {exposure_ms: 0, line_time_us: 0, latency_ms: 0}\nmotion: {}\n", "2");
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  static ScratchDir* dir_;
};
ScratchDir* DatasetTiming::dir_ = nullptr;

TEST_F(DatasetTiming, MovingArmImagesDifferFromStillOnes) {
  for (int i = 0; i < 2; ++i) {
    const Json L = labels_of(*dir_ / "timed", i);
    for (const Json& cam : L["cameras"]) {
      const std::string png = cam["image"];
      SCOPED_TRACE(std::to_string(i) + " " + png);
      EXPECT_NE(read_text(*dir_ / "timed" / sample_dir_name(i) / png),
                read_text(*dir_ / "still" / sample_dir_name(i) / png));
      // The motion is fast enough to blur: the centre travels some pixels over its exposure.
      EXPECT_GT(cam["P"]["blur_px"].get<double>(), 0.5);
    }
  }
}

TEST_F(DatasetTiming, AnExposureOfAStillArmChangesNoPixel) {
  // Every sub-frame is the same picture, so each row's mean is its value (the means are exact).
  for (int i = 0; i < 2; ++i)
    for (const Json& cam : labels_of(*dir_ / "still", i)["cameras"]) {
      const std::string png = cam["image"];
      EXPECT_EQ(read_text(*dir_ / "exposed_still_arm" / sample_dir_name(i) / png),
                read_text(*dir_ / "still" / sample_dir_name(i) / png))
          << png;
    }
  // Its labels still state the timing, with no blur.
  const Json L = labels_of(*dir_ / "exposed_still_arm", 0);
  EXPECT_EQ(L["cameras"][0]["P"]["blur_px"].get<double>(), 0.0);
  EXPECT_GT(L["cameras"][0]["timing"]["exposure_ms"].get<double>(), 0.0);
}

TEST_F(DatasetTiming, AnInstantaneousTimingIsTheStillSample) {
  // The timed path with a zero exposure and line time and no motion: every image, depth and mask
  // the still one's, and the labels too once the timing's own fields are taken out.
  for (int i = 0; i < 2; ++i) {
    const fs::path a = *dir_ / "instantaneous" / sample_dir_name(i),
                   b = *dir_ / "still" / sample_dir_name(i);
    int pngs = 0;
    for (const auto& e : fs::directory_iterator(b))
      if (e.path().extension() == ".png") {
        EXPECT_EQ(read_text(a / e.path().filename()), read_text(e.path())) << e.path();
        ++pngs;
      }
    EXPECT_EQ(pngs, 12);  // 3 cameras: image, depth, mask, visible mask
    Json timed = labels_of(*dir_ / "instantaneous", i);
    EXPECT_EQ(timed["motion"]["pose_time_ms"], 0.0);
    timed.erase("motion");
    for (Json& cam : timed["cameras"]) {
      EXPECT_EQ(cam["timing"]["reference_time_ms"], 0.0);
      cam.erase("timing");
      cam.erase("tag_model");
      for (Json* p : {&cam["P"], &cam["tag_corners"][0], &cam["tag_corners"][1],
                      &cam["tag_corners"][2], &cam["tag_corners"][3]}) {
        EXPECT_EQ((*p)["time_ms"], 0.0);
        EXPECT_EQ((*p)["blur_px"], 0.0);
        p->erase("time_ms");
        p->erase("blur_px");
      }
    }
    EXPECT_EQ(timed, labels_of(*dir_ / "still", i));
  }
}

TEST_F(DatasetTiming, SameSeedSameDatasetWhateverTheJobs) {
  const auto a = files_of(*dir_ / "timed"), b = files_of(*dir_ / "timed_one_job");
  ASSERT_FALSE(a.empty());
  ASSERT_EQ(a.size(), b.size());
  for (const auto& [name, bytes] : a) {
    ASSERT_TRUE(b.count(name)) << name;
    EXPECT_TRUE(b.at(name) == bytes) << name;
  }
}

// The labels against their definition, recomputed here. Tolerances: the controller's kinematics
// and MuJoCo's agree to 1e-6 mm (tests/integration/test_kinematics_matches_mujoco.cpp), 1e-4 mm
// leaves room for the degrees the labels hold the joints in; a pixel 1e-3 px (a lever of well under
// 10 px per mm at these distances); a time 1e-6 ms (the row's fixed point stops within 1e-9 rows).
TEST_F(DatasetTiming, PointLabelsAreTheirRowsMidExposureTruth) {
  for (int i = 0; i < 2; ++i) {
    const Json L = labels_of(*dir_ / "timed", i);
    const Json still = labels_of(*dir_ / "still", i);
    const Json& m = L["motion"];
    // The drawn velocities, within their ranges.
    EXPECT_GE(m["theta2_deg_per_s"].get<double>(), 60.0);
    EXPECT_LE(m["theta2_deg_per_s"].get<double>(), 120.0);
    const Eigen::Vector4d v(m["theta1_deg_per_s"].get<double>() * kRad,
                            m["theta2_deg_per_s"].get<double>() * kRad, m["d3_mm_per_s"],
                            m["theta4_deg_per_s"].get<double>() * kRad);
    const Json& pj = m["pose_joints"];
    const Eigen::Vector4d q0(pj["theta1_deg"].get<double>() * kRad,
                             pj["theta2_deg"].get<double>() * kRad, pj["d3_mm"],
                             pj["theta4_deg"].get<double>() * kRad);
    const double pose_ms = m["pose_time_ms"];
    // The arm at instant t, and where a corner goes: the tool turns about z by the yaw's change.
    const auto tool_at = [&](double t_ms) {
      const Eigen::Vector4d qt = q0 + v * (t_ms - pose_ms) / 1000.0;
      return controller::forward_kinematics({qt[0], qt[1], qt[2], qt[3]});
    };
    const Eigen::Vector3d P_still = vec(still["cameras"][0]["P"]["position_mm"]);
    const auto point_at = [&](int k, double t_ms) -> Eigen::Vector3d {
      if (k < 0) return tool_at(t_ms);
      const double turn = (v[0] + v[1] + v[3]) * (t_ms - pose_ms) / 1000.0;
      const Eigen::Vector3d offset =
          vec(still["cameras"][0]["tag_corners"][k]["position_mm"]) - P_still;
      return tool_at(t_ms) + Eigen::AngleAxisd(turn, Eigen::Vector3d::UnitZ()) * offset;
    };
    double longest_span_ms = 0.0;
    for (const Json& cam : L["cameras"]) {
      const Json& t = cam["timing"];
      const double E = t["exposure_ms"], line_ms = t["line_time_us"].get<double>() / 1000.0;
      const int n = t["subframes"];
      const int h = cam["height_px"];
      longest_span_ms = std::max(longest_span_ms, (h - 1) * line_ms + E);
      Eigen::Matrix3d K, R;
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) K(r, c) = cam["K"][r][c], R(r, c) = cam["R_CW"][r][c];
      const Eigen::Vector3d o = vec(cam["position_mm"]);
      const auto project = [&](const Eigen::Vector3d& p) -> Eigen::Vector2d {
        const Eigen::Vector3d x = K * R * (p - o);
        return {x.x() / x.z(), x.y() / x.z()};
      };
      for (int k = -1; k < 4; ++k) {
        const Json& label = k < 0 ? cam["P"] : cam["tag_corners"][k];
        SCOPED_TRACE("sample " + std::to_string(i) + " " + cam["name"].get<std::string>() +
                     " point " + std::to_string(k));
        const double time = label["time_ms"];
        const Eigen::Vector2d px(label["pixel_px"][0], label["pixel_px"][1]);
        // Its time is the middle of the exposure of the row it is seen on.
        const double row = std::clamp(px.y(), 0.0, h - 1.0);
        EXPECT_NEAR(time, row * line_ms + E / 2, 1e-6);
        // Where it is then, and where that projects.
        EXPECT_LE((vec(label["position_mm"]) - point_at(k, time)).norm(), 1e-4);
        EXPECT_LE((project(point_at(k, time)) - px).norm(), 1e-3);
        // Its blur: the path of its projection over its row's exposure, through the ends and the
        // sub-frame instants.
        const double start = row * line_ms;
        std::vector<double> instants{start};
        for (int j = 0; j < n; ++j) instants.push_back(start + (j + 0.5) * E / n);
        instants.push_back(start + E);
        double path = 0.0;
        for (std::size_t j = 1; j < instants.size(); ++j)
          path +=
              (project(point_at(k, instants[j])) - project(point_at(k, instants[j - 1]))).norm();
        EXPECT_NEAR(label["blur_px"].get<double>(), path, 1e-3);
      }
      // The camera's reference instant is the centre's, its latency the timestamp's offset.
      EXPECT_EQ(t["reference_time_ms"], cam["P"]["time_ms"]);
      EXPECT_EQ(t["timestamp_ms"], t["latency_ms"]);
      EXPECT_GE(t["latency_ms"].get<double>(), 20.0);
      EXPECT_LE(t["latency_ms"].get<double>(), 40.0);
      // A rolling shutter sees the corners on their own rows, so at their own times.
      EXPECT_NE(cam["tag_corners"][0]["time_ms"], cam["tag_corners"][2]["time_ms"]);
    }
    // The drawn pose is the arm's at the middle of the longest frame.
    EXPECT_NEAR(pose_ms, longest_span_ms / 2, 1e-9);
  }
}

TEST_F(DatasetTiming, CocoAndBopCarryTheTiming) {
  const Json coco = Json::parse(read_text(*dir_ / "timed" / "annotations.json"));
  const Json L = labels_of(*dir_ / "timed", 1);
  const int cameras = static_cast<int>(L["cameras"].size());
  for (int c = 0; c < cameras; ++c) {
    const Json& cam = L["cameras"][c];
    const long id = 1L * cameras + c + 1;  // coco_image_id
    const auto image = std::find_if(coco["images"].begin(), coco["images"].end(),
                                    [&](const Json& j) { return j["id"] == id; });
    ASSERT_NE(image, coco["images"].end());
    for (const char* key :
         {"exposure_ms", "line_time_us", "latency_ms", "reference_time_ms", "blur_px"})
      EXPECT_EQ((*image)[key], cam["timing"][key]) << key;
    const auto ann = std::find_if(coco["annotations"].begin(), coco["annotations"].end(),
                                  [&](const Json& j) { return j["image_id"] == id; });
    ASSERT_NE(ann, coco["annotations"].end());
    EXPECT_EQ((*ann)["keypoint_times_ms"][0], cam["P"]["time_ms"]);
    EXPECT_EQ((*ann)["keypoint_times_ms"][3], cam["tag_corners"][2]["time_ms"]);
    EXPECT_EQ((*ann)["keypoint_blur_px"][4], cam["tag_corners"][3]["blur_px"]);
    // BOP: the pose is the tag's at the reference instant, the camera file states the timing.
    const fs::path scene = *dir_ / "timed" / "bop" / "train" / ("00000" + std::to_string(c));
    const Json info = Json::parse(read_text(scene / "scene_gt_info.json"))["1"][0];
    EXPECT_EQ(info["reference_time_ms"], cam["timing"]["reference_time_ms"]);
    EXPECT_EQ(info["blur_px"], cam["timing"]["blur_px"]);
    const Json sc = Json::parse(read_text(scene / "scene_camera.json"))["1"];
    EXPECT_EQ(sc["latency_ms"], cam["timing"]["latency_ms"]);
    const Json gt = Json::parse(read_text(scene / "scene_gt.json"))["1"][0];
    Eigen::Matrix3d R;
    for (int r = 0; r < 3; ++r)
      for (int k = 0; k < 3; ++k) R(r, k) = cam["R_CW"][r][k];
    const Eigen::Vector3d t_m2c =
        R * (vec(cam["tag_model"]["position_mm"]) - vec(cam["position_mm"]));
    EXPECT_LE((Eigen::Vector3d(gt["cam_t_m2c"][0], gt["cam_t_m2c"][1], gt["cam_t_m2c"][2]) - t_m2c)
                  .norm(),
              1e-9);
    // The tag model at the reference instant: its face's centre (half its thickness out along its
    // z) is the centre label's position then.
    Eigen::Matrix3d R_WM;
    for (int r = 0; r < 3; ++r)
      for (int k = 0; k < 3; ++k) R_WM(r, k) = cam["tag_model"]["R_WM"][r][k];
    const Eigen::Vector3d face = vec(cam["tag_model"]["position_mm"]) +
                                 R_WM.col(2) * cam["tag_model"]["size_mm"][2].get<double>() / 2;
    EXPECT_LE((face - vec(cam["P"]["position_mm"])).norm(), 1e-9);
  }
}

}  // namespace
}  // namespace sm7::app
