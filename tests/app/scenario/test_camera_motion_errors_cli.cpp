// Bad camera-motion keys (cameras[i].bump, cameras[i].jitter: docs/scenarios.md, "Cameras that
// move") through the real CLI: one message naming the file, the key and what was expected; exit 2;
// no output written. And the same keys when valid are accepted.
#include <gtest/gtest.h>

#include <cctype>
#include <filesystem>
#include <string>
#include <vector>

#include "support_cli.hpp"

namespace sm7::app {
namespace {

using testing::run_cli;
using testing::ScratchDir;
namespace fs = std::filesystem;

// A small valid scenario; MOTION is replaced by each case's keys of camera `side`.
const char* kTemplate = R"(name: small
seed: 3
cameras:
  - name: front
    position_mm: [2650, -50, 800]
    look_at_mm: [450, -50, 200]
    fovy_deg: 18
    resolution_px: [640, 480]
  - name: side
    position_mm: [2300, 900, 700]
    look_at_mm: [450, -50, 200]
    fovy_deg: 18
    resolution_px: [640, 480]
MOTION
target:
  position_mm: [512.949, -243.686, 132.3]
trajectory:
  steps: 5
  start: {theta1_deg: 40, theta2_deg: -95, d3_mm: 40, theta4_deg: 55}
  approach_mm: [510, -240, 135]
)";

std::string with_motion(const std::string& motion) {
  std::string text = kTemplate;
  text.replace(text.find("MOTION"), 6, motion);
  return text;
}

struct Case {
  const char* what;
  const char* motion;
  const char* key;       // must appear in the message
  const char* expected;  // a fragment of the "expected ..." part
};

class CameraMotionErrors : public ::testing::TestWithParam<Case> {};

TEST_P(CameraMotionErrors, ExitTwoNamingFileAndKeyWithNoOutput) {
  const Case& c = GetParam();
  // `run` and `render` read the scenario through the same loader; both are checked on one case.
  const std::vector<std::string> commands =
      std::string(c.what) == "bump past the trajectory"
          ? std::vector<std::string>{"run", "render --step 0"}
          : std::vector<std::string>{"run"};
  for (const std::string& command : commands) {
    SCOPED_TRACE(command);
    const ScratchDir dir("motion");
    const fs::path file = dir.write("bad.yaml", with_motion(c.motion));
    const fs::path out = dir / "out";
    const auto r = run_cli(command + " '" + file.string() + "' -o '" + out.string() + "'");
    EXPECT_EQ(r.exit_code, 2) << c.what << "\n" << r.err;
    EXPECT_NE(r.err.find(file.string()), std::string::npos) << c.what << ": " << r.err;
    EXPECT_NE(r.err.find(c.key), std::string::npos) << c.what << ": no key in: " << r.err;
    EXPECT_NE(r.err.find(c.expected), std::string::npos) << c.what << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(fs::exists(out)) << c.what << ": output written";
  }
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
      std::string name = param.param.what;
      for (char& ch : name) ch = std::isalnum(static_cast<unsigned char>(ch)) ? ch : '_';
      return name;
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

}  // namespace
}  // namespace sm7::app
