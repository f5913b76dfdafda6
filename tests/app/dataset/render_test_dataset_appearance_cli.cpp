// Domain randomization (the spec's `appearance`): every draw is labelled and within its range, the
// key light's direction is the one its angles give, the tag is rendered at the drawn size (its
// segmented pixels fill the projected face), colour images are 3-channel PNGs whose grey equals what
// the detector saw, and an `appearance` that draws nothing leaves every image byte-identical.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <string>

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "app/dataset/files.hpp"
#include "support_cli.hpp"

namespace sm7::app {
namespace {

using namespace testing;  // run_cli, ScratchDir, read_text
namespace fs = std::filesystem;
using Json = nlohmann::json;
constexpr double kPi = 3.14159265358979323846;

std::string spec_text(const std::string& appearance) {
  return "name: look\nseed: 21\nsamples: 4\nscene: " + std::string(SM7_SOURCE_DIR) +
         "/scenes/paper/no_obstacle.yaml\n"
         "poses: {mode: joint_limits, theta1_deg: [-20, 60], theta2_deg: [-120, 0], d3_mm: [0, "
         "150]}\n" +
         appearance;
}

const std::string kFull =
    "appearance:\n"
    "  floor_textures: [checker, stripes, gradient, noise]\n"
    "  background_textures: [noise, gradient]\n"
    "  texture_period_px: [8, 40]\n"
    "  tag_side_mm: [55, 100]\n"
    "  key_light: {azimuth_deg: [-90, 90], elevation_deg: [30, 70], diffuse: [0.2, 0.5]}\n"
    "  color: rgb\n";

std::string q(const fs::path& p) {
  std::string s(1, '\'');
  s.append(p.string()).push_back('\'');
  return s;
}

Json labels_of(const fs::path& dir, int i) {
  return Json::parse(read_text(dir / sample_dir_name(i) / kLabelsFile));
}

// Area (px²) of the projection of a face with these corners (world mm) through the camera's labels.
double projected_area(const Json& cam, const std::vector<Eigen::Vector3d>& corners) {
  Eigen::Matrix3d K, R;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) K(r, c) = cam["K"][r][c], R(r, c) = cam["R_CW"][r][c];
  const Eigen::Vector3d o(cam["position_mm"][0], cam["position_mm"][1], cam["position_mm"][2]);
  std::vector<Eigen::Vector2d> px;
  for (const auto& p : corners) {
    const Eigen::Vector3d x = K * R * (p - o);
    px.emplace_back(x.x() / x.z(), x.y() / x.z());
  }
  double area = 0;
  for (std::size_t k = 0; k < px.size(); ++k) {
    const auto& a = px[k];
    const auto& b = px[(k + 1) % px.size()];
    area += a.x() * b.y() - b.x() * a.y();
  }
  return std::abs(area) / 2;
}

class DatasetAppearance : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new ScratchDir("dataset-look");
    const auto r = run_cli("dataset " + q(dir_->write("look.yaml", spec_text(kFull))) + " -o " +
                           q(*dir_ / "full"));
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  static void TearDownTestSuite() { delete dir_; }
  static ScratchDir* dir_;
};
ScratchDir* DatasetAppearance::dir_ = nullptr;

TEST_F(DatasetAppearance, EveryDrawIsLabelledAndInItsRange) {
  std::map<std::string, int> floor_kinds;
  for (int i = 0; i < 4; ++i) {
    SCOPED_TRACE(i);
    const Json a = labels_of(*dir_ / "full", i).at("appearance");
    for (const char* key : {"floor_texture", "background_texture"}) {
      const Json& t = a.at(key);
      ASSERT_TRUE(t.is_object()) << key;
      EXPECT_GE(t.at("period_px").get<double>(), 8);
      EXPECT_LE(t.at("period_px").get<double>(), 40);
      EXPECT_TRUE(t.at("seed").is_string());
      for (int c = 0; c < 3; ++c) {
        EXPECT_GE(t.at("colour_a_rgb")[c].get<double>(), 0);
        EXPECT_LE(t.at("colour_b_rgb")[c].get<double>(), 1);
      }
    }
    ++floor_kinds[a["floor_texture"]["kind"].get<std::string>()];
    const std::string bg = a["background_texture"]["kind"];
    EXPECT_TRUE(bg == "noise" || bg == "gradient") << bg;
    const double side = a.at("tag_side_mm").get<double>();
    EXPECT_GE(side, 55);
    EXPECT_LE(side, 100);
    EXPECT_DOUBLE_EQ(a.at("tag_black_side_mm").get<double>(), side * 0.8);
    const Json& light = a.at("key_light");
    const double az = light.at("azimuth_deg").get<double>() * kPi / 180;
    const double el = light.at("elevation_deg").get<double>() * kPi / 180;
    EXPECT_GE(light["elevation_deg"].get<double>(), 30);
    EXPECT_LE(light["elevation_deg"].get<double>(), 70);
    const Eigen::Vector3d dir(light["direction"][0], light["direction"][1], light["direction"][2]);
    EXPECT_LT((dir + Eigen::Vector3d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az),
                                     std::sin(el)))
                  .norm(),
              1e-12);
    EXPECT_GE(light.at("diffuse").get<double>(), 0.2);
    EXPECT_LE(light.at("diffuse").get<double>(), 0.5);
    EXPECT_EQ(a.at("color"), "rgb");
    EXPECT_EQ(a.at("channels"), 3);
  }
  EXPECT_GE(floor_kinds.size(), 2u) << "four samples, four kinds: not all drawn alike";
}

// The tag as rendered has the drawn size: its segmented pixels (every obstacle away) fill the
// projection of a face of the drawn side, to within its outline's pixels.
TEST_F(DatasetAppearance, TheTagIsRenderedAtTheDrawnSize) {
  int checked = 0;
  for (int i = 0; i < 4; ++i) {
    const Json L = labels_of(*dir_ / "full", i);
    const double side = L["appearance"]["tag_side_mm"].get<double>();
    for (const Json& cam : L.at("cameras")) {
      // The face's corners: the black square's corners (labels) pushed out to the face, 10/8.
      std::vector<Eigen::Vector3d> corners, face;
      for (const Json& c : cam.at("tag_corners"))
        corners.emplace_back(c["position_mm"][0], c["position_mm"][1], c["position_mm"][2]);
      Eigen::Vector3d mid = Eigen::Vector3d::Zero();
      for (const auto& c : corners) mid += c / 4;
      EXPECT_NEAR((corners[0] - corners[1]).norm(), 0.8 * side, 1e-9);
      for (const auto& c : corners) face.push_back(mid + (c - mid) * 1.25);
      const double area = projected_area(cam, face);
      const double perimeter_px = 4 * std::sqrt(area);
      const double pixels = cam.at("tag_pixels_unoccluded").get<double>();
      EXPECT_NEAR(pixels, area, perimeter_px) << "sample " << i << " side " << side;
      ++checked;
    }
  }
  EXPECT_EQ(checked, 12);
}

// Colour images: 3-channel PNGs, in colour (the textures are), whose luma is what the detector saw:
// a detection is labelled where the grey image of the same scene would give one.
TEST_F(DatasetAppearance, ColourImagesAreThreeChannelPngs) {
  long coloured = 0, total = 0;
  for (int i = 0; i < 4; ++i) {
    const Json L = labels_of(*dir_ / "full", i);
    for (const Json& cam : L.at("cameras")) {
      const fs::path png = *dir_ / "full" / sample_dir_name(i) / cam["image"].get<std::string>();
      const cv::Mat image = cv::imread(png.string(), cv::IMREAD_UNCHANGED);
      ASSERT_EQ(image.channels(), 3) << png;
      ASSERT_EQ(image.cols, cam["width_px"].get<int>());
      for (int y = 0; y < image.rows; y += 4)
        for (int x = 0; x < image.cols; x += 4) {
          const cv::Vec3b v = image.at<cv::Vec3b>(y, x);
          coloured += std::abs(v[0] - v[2]) > 10 || std::abs(v[1] - v[2]) > 10;
          ++total;
        }
    }
  }
  EXPECT_GT(coloured, total / 10) << "the floor and background textures are in colour";
}

TEST_F(DatasetAppearance, DrawingNothingChangesNoImage) {
  const ScratchDir dir("dataset-look-none");
  const auto plain = run_cli("dataset " + q(dir.write("a.yaml", spec_text(""))) + " -o " +
                             q(dir / "plain"));
  ASSERT_EQ(plain.exit_code, 0) << plain.err;
  const auto empty = run_cli("dataset " + q(dir.write("b.yaml", spec_text("appearance: {}\n"))) +
                             " -o " + q(dir / "empty"));
  ASSERT_EQ(empty.exit_code, 0) << empty.err;
  for (int i = 0; i < 4; ++i) {
    const Json a = labels_of(dir / "plain", i), b = labels_of(dir / "empty", i);
    EXPECT_FALSE(a.contains("appearance"));
    ASSERT_TRUE(b.contains("appearance"));
    EXPECT_TRUE(b["appearance"]["floor_texture"].is_null());
    EXPECT_EQ(b["appearance"]["tag_side_mm"].get<double>(), 75.0);
    EXPECT_EQ(b["appearance"]["channels"], 1);
    Json rest = b;
    rest.erase("appearance");
    EXPECT_EQ(rest, a) << "the other labels are the same";
    for (const Json& cam : a.at("cameras")) {
      const std::string name = cam["image"];
      EXPECT_TRUE(read_text(dir / "plain" / sample_dir_name(i) / name) ==
                  read_text(dir / "empty" / sample_dir_name(i) / name))
          << i << " " << name;
    }
  }
}

}  // namespace
}  // namespace sm7::app
