// Bad camera-motion keys (cameras[i].bump, cameras[i].jitter: docs/scenarios.md, "Cameras that
// move") through the real CLI: one message naming the file, the key and what was expected; exit 2;
// no output written. And the same keys when valid are accepted.
#include <gtest/gtest.h>

#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

#include "support_bad_input.hpp"
#include "support_cli.hpp"

namespace sm7::app {
namespace {

using testing::run_cli;
using testing::ScratchDir;
namespace fs = std::filesystem;

// The small valid scenario with `motion` (keys of camera `side`) after its cameras.
std::string with_motion(const std::string& motion) {
  return testing::replace_once(testing::kSmallScenario, "target:\n", motion + "\ntarget:\n");
}

struct Case {
  const char* what;
  const char* motion;
  const char* key;       // must appear in the message
  const char* expected;  // a fragment of the "expected ..." part
};
// What ctest's test list shows of a case (gtest prints a type it does not know as its bytes).
void PrintTo(const Case& c, std::ostream* os) { *os << c.what; }

class CameraMotionErrors : public ::testing::TestWithParam<Case> {};

TEST_P(CameraMotionErrors, ExitTwoNamingFileAndKeyWithNoOutput) {
  const Case& c = GetParam();
  testing::expect_rejected("run", with_motion(c.motion), c.what, c.key, c.expected);
  // `render` reads the scenario through the same loader; it is checked on one case.
  if (std::string(c.what) == "bump past the trajectory")
    testing::expect_rejected("render", with_motion(c.motion), c.what, c.key, c.expected,
                             "--step 0");
}

INSTANTIATE_TEST_SUITE_P(
    Cli, CameraMotionErrors,
    ::testing::Values(
        Case{"bump past the trajectory", "    bump: {at_step: 5, translate_mm: [1, 0, 0]}",
             "cameras[1].bump.at_step", "a step of the trajectory, 0..4"},
        Case{"bump at a negative step", "    bump: {at_step: -1}", "cameras[1].bump.at_step",
             "whole number in [0"},
        Case{"bump without its step", "    bump: {translate_mm: [1, 0, 0]}",
             "cameras[1].bump.at_step", "missing"},
        Case{"bump turning the target out of view", "    bump: {at_step: 2, rotate_deg: [0, 30, 0]}",
             "cameras[1].bump", "leaves the target"},
        Case{"bump moving the tool out of view",
             // Turned 10 degrees left, `side` still has the target (x ~ 445 px) but not the start
             // of the trajectory, ~205 px right of it (x ~ 654 px > 639.5).
             "    bump: {at_step: 0, rotate_deg: [0, -10, 0]}", "cameras[1].bump",
             "tool point of step 0"},
        Case{"bump moving the camera away from the target",
             "    bump: {at_step: 1, translate_mm: [0, 2000, 0]}", "cameras[1].bump",
             "leaves the target"},
        Case{"bump angle too large", "    bump: {at_step: 1, rotate_deg: [0, 0, 95]}",
             "cameras[1].bump.rotate_deg", "[-90, 90]"},
        Case{"bump NaN", "    bump: {at_step: 1, translate_mm: [.nan, 0, 0]}",
             "cameras[1].bump.translate_mm", "number"},
        Case{"bump unknown key", "    bump: {at_step: 1, shift_mm: [1, 0, 0]}",
             "cameras[1].bump.shift_mm", "known keys"},
        Case{"negative jitter", "    jitter: {translate_mm: -0.1}", "cameras[1].jitter.translate_mm",
             "[0, 50]"},
        Case{"NaN jitter", "    jitter: {rotate_deg: .nan}", "cameras[1].jitter.rotate_deg",
             "number"},
        Case{"jitter too large", "    jitter: {rotate_deg: 6}", "cameras[1].jitter.rotate_deg",
             "[0, 5]"},
        Case{"jitter with no spread", "    jitter: {}", "cameras[1].jitter", "at least one of"},
        Case{"jitter not a map", "    jitter: 0.5", "cameras[1].jitter", "a map"},
        Case{"jitter duplicated key", "    jitter: {translate_mm: 0.1, translate_mm: 0.2}",
             "translate_mm", "each key once"}),
    [](const ::testing::TestParamInfo<Case>& param) {
      return testing::param_name(param.param.what);
    });

// A bump that only shifts the tool's track a little within the image is accepted.
TEST(CameraMotionKeys, ValidBumpAndJitterLoad) {
  const ScratchDir dir("motion");
  const fs::path file = dir.write(
      "ok.yaml", with_motion("    bump: {at_step: 2, translate_mm: [10, 0, 0], rotate_deg: [0, 1, 0]}\n"
                             "    jitter: {translate_mm: 0.2, rotate_deg: 0.02}"));
  const auto r = run_cli("export-scene '" + file.string() + "' -o '" + (dir / "out").string() + "'");
  EXPECT_EQ(r.exit_code, 0) << r.err;
}

// The view check projects through the camera's own lens, as the ground truth does. Turned 9
// degrees left, `side` has the start of the trajectory at x ~ 628 px through its 18-degree pinhole
// (inside, < 639.5), and at ~ 647 px through a pincushion k1 = 1.5 (outside); turned 10 degrees, at
// ~ 655 px (outside), and at ~ 586 px with intrinsics whose principal point is 69.5 px left of the
// centre (inside).
TEST(CameraMotionKeys, TheViewCheckProjectsThroughTheCamerasOwnLens) {
  const ScratchDir dir("motion_lens");
  const auto loads = [&](const std::string& name, const std::string& yaml) {
    const fs::path file = dir.write(name + ".yaml", yaml);
    const auto r =
        run_cli("export-scene '" + file.string() + "' -o '" + (dir / name).string() + "'");
    EXPECT_EQ(r.exit_code, 0) << name << ": " << r.err;
  };
  const std::string turned_9 = "    bump: {at_step: 0, rotate_deg: [0, -9, 0]}";
  const std::string turned_10 = "    bump: {at_step: 0, rotate_deg: [0, -10, 0]}";
  loads("pinhole_9", with_motion(turned_9));
  testing::expect_rejected("run", with_motion("    distortion: {k1: 1.5}\n" + turned_9),
                           "bump with a lens moving the tool out of view", "cameras[1].bump",
                           "tool point of step 0");
  // `side` is the last camera: its fovy_deg replaced by intrinsics.
  const auto with_intrinsics = [](double cx_px, const std::string& motion) {
    return testing::replace_once(
        testing::kSmallScenario, "    fovy_deg: 18\n    resolution_px: [640, 480]\ntarget:\n",
        "    intrinsics: {fx_px: 1515.3, fy_px: 1515.3, cx_px: " + std::to_string(cx_px) +
            ", cy_px: 239.5}\n    resolution_px: [640, 480]\n" + motion + "\ntarget:\n");
  };
  loads("intrinsics_10", with_intrinsics(250.0, turned_10));
  testing::expect_rejected("run", with_intrinsics(319.5, turned_10),
                           "bump with centred intrinsics moving the tool out of view",
                           "cameras[1].bump", "tool point of step 0");
}

}  // namespace
}  // namespace sm7::app
