// `sm7sim render` and `sm7sim export-scene` on the paper's default scene, through the real CLI.
#include <gtest/gtest.h>

#include <mujoco/mujoco.h>
#include <cmath>

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "controller/sm7_kinematics.hpp"
#include "support_cli.hpp"

namespace sm7::app {
namespace {

using namespace testing;  // run_cli, ScratchDir, read_text, kPaperScene
namespace fs = std::filesystem;

Eigen::Vector3d vec3(const nlohmann::json& j) {
  return Eigen::Vector3d(j[0].get<double>(), j[1].get<double>(), j[2].get<double>());
}

TEST(RenderCli, WritesOneGreyImagePerCameraAndGroundTruth) {
  const ScratchDir dir("render");
  const auto r =
      run_cli("render '" + kPaperScene + "' --step 0 -o '" + (dir / "out").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json frame = nlohmann::json::parse(read_text(dir / "out/frame.json"));
  ASSERT_EQ(frame["cameras"].size(), 3u);
  EXPECT_EQ(frame["step"], 0);
  EXPECT_TRUE(frame["settled"]);

  // P from the encoders through equation (1), and MuJoCo's own P, agree to the encoder resolution
  // (2^20 counts per revolution: 0.004 mm at 650 mm reach).
  const auto& j = frame["joints"];
  const controller::JointSet q{j["theta1_deg"].get<double>() * M_PI / 180.0,
                               j["theta2_deg"].get<double>() * M_PI / 180.0, j["d3_mm"],
                               j["theta4_deg"].get<double>() * M_PI / 180.0};
  EXPECT_LE((controller::forward_kinematics(q) - vec3(frame["P_mm"])).norm(), 1e-9);
  EXPECT_LE((vec3(frame["P_mm"]) - vec3(frame["P_simulated_mm"])).norm(), 0.01);

  for (const auto& cam : frame["cameras"]) {
    const cv::Mat image =
        cv::imread((dir / "out" / cam["image"].get<std::string>()).string(), cv::IMREAD_UNCHANGED);
    ASSERT_FALSE(image.empty()) << cam["image"];
    EXPECT_EQ(image.type(), CV_8UC1) << "8-bit monochrome";
    EXPECT_EQ(image.cols, 640);
    EXPECT_EQ(image.rows, 480);
    EXPECT_EQ(cam["image"], cam["name"].get<std::string>() + ".png");

    // The ground-truth pixel of P, recomputed here from K, R_CW and the camera position in the file
    // (the camera block: 3 x 3 matrices as three rows).
    Eigen::Matrix3d R, K;
    for (int k = 0; k < 9; ++k) R(k / 3, k % 3) = cam["R_CW"][k / 3][k % 3];
    for (int k = 0; k < 9; ++k) K(k / 3, k % 3) = cam["K"][k / 3][k % 3];
    EXPECT_LE((R * R.transpose() - Eigen::Matrix3d::Identity()).norm(), 1e-12);
    EXPECT_EQ(K(2, 2), 1.0);
    EXPECT_EQ(K(0, 1), 0.0);
    // The principal point of a 640 x 480 image in the pixel convention, and fy from fovy_deg.
    EXPECT_EQ(K(0, 2), 319.5);
    EXPECT_EQ(K(1, 2), 239.5);
    EXPECT_NEAR(K(1, 1), 240.0 / std::tan(0.5 * cam["fovy_deg"].get<double>() * M_PI / 180.0),
                1e-9);
    const Eigen::Vector3d p_C = R * (vec3(cam["P"]["position_mm"]) - vec3(cam["position_mm"]));
    const Eigen::Vector3d uvw = K * p_C;
    const double u = uvw.x() / uvw.z();
    const double v = uvw.y() / uvw.z();
    EXPECT_NEAR(cam["P"]["pixel_px"][0].get<double>(), u, 1e-9);
    EXPECT_NEAR(cam["P"]["pixel_px"][1].get<double>(), v, 1e-9);
    EXPECT_TRUE(cam["P"]["visible"]) << cam["name"];
    ASSERT_EQ(cam["tag_corners"].size(), 4u);
    for (const auto& corner : cam["tag_corners"]) EXPECT_TRUE(corner["visible"]);
    // The tag is upright: corners bottom-left, bottom-right, top-right, top-left (y grows down).
    const auto px = [&](int k, int a) {
      return cam["tag_corners"][k]["pixel_px"][a].get<double>();
    };
    EXPECT_LT(px(0, 0), px(1, 0));
    EXPECT_GT(px(1, 1), px(2, 1));
    EXPECT_GT(px(2, 0), px(3, 0));
    // The tag's pixels in the image are the bright/dark pattern of a tag, not background: the
    // white border ring around P is white.
    EXPECT_GT(image.at<std::uint8_t>(static_cast<int>(std::lround(0.5 * (px(0, 1) + px(3, 1)))),
                                     static_cast<int>(std::lround(px(0, 0) - 2.0))),
              200);
  }
  // Nothing else is left in the folder or beside it (no staging leftovers): three images,
  // frame.json, provenance.json and the marker of render's output.
  int files = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir / "out")) ++files;
  EXPECT_EQ(files, 6);
  EXPECT_TRUE(fs::is_regular_file(dir / "out/.sm7-output.json"));
  int beside = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir.path())) ++beside;
  EXPECT_EQ(beside, 1);
}

TEST(RenderCli, ExportedSceneLoadsInMujocoWithoutWarnings) {
  const ScratchDir dir("export");
  const auto r =
      run_cli("export-scene '" + kPaperScene + "' -o '" + (dir / "scene").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* f : {"scene.xml", "sm7.xml", "tag_tool.png", "tag_target.png"}) {
    EXPECT_TRUE(fs::exists(dir / "scene" / f)) << f;
  }
  static std::vector<std::string> warnings;
  mju_user_warning = [](const char* msg) { warnings.emplace_back(msg); };
  char error[1000] = "";
  mjModel* m =
      mj_loadXML((dir / "scene/scene.xml").string().c_str(), nullptr, error, sizeof(error));
  ASSERT_NE(m, nullptr) << error;
  EXPECT_EQ(m->ncam, 3);
  EXPECT_EQ(m->ntex, 2);
  mj_deleteModel(m);
  EXPECT_TRUE(warnings.empty()) << warnings.front();
}

}  // namespace
}  // namespace sm7::app
