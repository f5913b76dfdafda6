// The lens keys of a scenario camera (app/scenario/camera_lens.hpp), through the real CLI: a valid
// lens loads (`render` writes its frame.json with the K and distortion given), and every kind of
// bad lens input gets one message naming the file, the key and what was expected, exit 2, and no
// output.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <ostream>

#include "support_bad_input.hpp"
#include "support_cli.hpp"

namespace sm7::app {
namespace {

using testing::run_cli;
using testing::ScratchDir;
namespace fs = std::filesystem;

// The small valid scenario with `lens` in place of its first camera's `fovy_deg: 18`.
std::string with_lens(const std::string& lens) {
  return testing::replace_once(testing::kSmallScenario, "    fovy_deg: 18\n", lens + "\n");
}

struct Case {
  const char* what;
  const char* lens;
  const char* key;       // must appear in the message
  const char* expected;  // a fragment of the "expected ..." part
};
// What ctest's test list shows of a case (gtest prints a type it does not know as its bytes).
void PrintTo(const Case& c, std::ostream* os) { *os << c.what; }

class LensErrors : public ::testing::TestWithParam<Case> {};

TEST_P(LensErrors, ExitTwoNamingFileAndKeyWithNoOutput) {
  const Case& c = GetParam();
  testing::expect_rejected("render", with_lens(c.lens), c.what, c.key, c.expected, "--step 0");
}

INSTANTIATE_TEST_SUITE_P(
    Cli, LensErrors,
    ::testing::Values(
        Case{"both fovy and intrinsics",
             "    fovy_deg: 18\n    intrinsics: {fx_px: 1500, fy_px: 1500, cx_px: 320, cy_px: 240}",
             "cameras[0].intrinsics", "either fovy_deg or intrinsics, not both"},
        Case{"neither fovy nor intrinsics", "    name_tag: x", "cameras[0]",
             "fovy_deg (degrees) or intrinsics"},
        Case{"missing focal length", "    intrinsics: {fx_px: 1500, cx_px: 320, cy_px: 240}",
             "cameras[0].intrinsics.fy_px", "missing"},
        Case{"NaN focal length",
             "    intrinsics: {fx_px: .nan, fy_px: 1500, cx_px: 320, cy_px: 240}",
             "cameras[0].intrinsics.fx_px", "a finite number"},
        Case{"principal point outside the image",
             "    intrinsics: {fx_px: 1500, fy_px: 1500, cx_px: 700, cy_px: 240}",
             "cameras[0].intrinsics.cx_px", "[-0.5, 639.5]"},
        Case{"pixels too far from square",
             "    intrinsics: {fx_px: 3100, fy_px: 1500, cx_px: 320, cy_px: 240}",
             "cameras[0].intrinsics.fx_px", "fx_px / fy_px in [0.5, 2]"},
        Case{"unknown intrinsics key",
             "    intrinsics: {fx_px: 1500, fy_px: 1500, cx_px: 320, cy_px: 240, skew: 0}",
             "cameras[0].intrinsics.skew", "known keys"},
        Case{"duplicated distortion key", "    fovy_deg: 18\n    distortion: {k1: -0.1, k1: 0.1}",
             "cameras[0].distortion.k1", "each key once"},
        Case{"unknown distortion key", "    fovy_deg: 18\n    distortion: {k4: 0.1}",
             "cameras[0].distortion.k4", "known keys"},
        Case{"NaN coefficient", "    fovy_deg: 18\n    distortion: {k2: .nan}",
             "cameras[0].distortion.k2", "a finite number"},
        Case{"coefficient out of range", "    fovy_deg: 18\n    distortion: {p1: 2}",
             "cameras[0].distortion.p1", "[-1, 1]"},
        Case{"distortion not a map", "    fovy_deg: 18\n    distortion: -0.1",
             "cameras[0].distortion", "a map {k1, k2, p1, p2, k3}"},
        // f = 1515 px, the corners at r = 0.264: g'(r) = 1 + 3 k1 r² < 0 past r = 0.18 for k1 = -10.
        Case{"radial fold", "    fovy_deg: 18\n    distortion: {k1: -10}", "cameras[0].distortion",
             "a distortion that does not fold the image"},
        Case{"target outside the distorted image",
             "    intrinsics: {fx_px: 1500, fy_px: 1500, cx_px: -0.5, cy_px: 240}",
             "cameras[0].look_at_mm", "a camera that sees the target"}),
    [](const ::testing::TestParamInfo<Case>& param) {
      return testing::param_name(param.param.what);
    });

TEST(LensKeys, ValidLensReachesTheGroundTruth) {
  const ScratchDir dir("lens-ok");
  const fs::path file =
      dir.write("ok.yaml",
                with_lens("    intrinsics: {fx_px: 1530, fy_px: 1510, cx_px: 326.4, cy_px: 233.1}\n"
                          "    distortion: {k1: -0.25, p2: 0.0004}"));
  const fs::path out = dir / "out";
  const auto r = run_cli("render '" + file.string() + "' --step 0 -o '" + out.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream in(out / "frame.json");
  const nlohmann::json frame = nlohmann::json::parse(in);
  const nlohmann::json& front = frame.at("cameras").at(0);
  EXPECT_EQ(front.at("K"),
            nlohmann::json::parse("[[1530.0,0.0,326.4],[0.0,1510.0,233.1],[0.0,0.0,1.0]]"));
  EXPECT_EQ(front.at("distortion"),
            nlohmann::json::parse(R"({"k1":-0.25,"k2":0.0,"p1":0.0,"p2":0.0004,"k3":0.0})"));
  // A pinhole camera's block has no distortion.
  EXPECT_FALSE(frame.at("cameras").at(1).contains("distortion"));
}

TEST(LensKeys, ATargetOnTheImagesOuterHalfPixelIsSeen) {
  // Looking straight at the target with the principal point at u = -0.4: the target's pixel is
  // -0.4, inside the image by the pixel convention (pixel 0 spans [-0.5, 0.5]) that the ground truth
  // uses (sim::CameraGeometry::in_image), so the scenario loads.
  const ScratchDir dir("lens-edge");
  const std::string lens = "    intrinsics: {fx_px: 1500, fy_px: 1500, cx_px: -0.4, cy_px: 240}";
  const fs::path file =
      dir.write("edge.yaml", testing::replace_once(with_lens(lens), "look_at_mm: [450, -50, 200]",
                                                   "look_at_mm: [512.949, -243.686, 132.3]"));
  const auto r =
      run_cli("render '" + file.string() + "' --step 0 -o '" + (dir / "out").string() + "'");
  EXPECT_EQ(r.exit_code, 0) << r.err;
}

}  // namespace
}  // namespace sm7::app
