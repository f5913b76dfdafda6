// A scenario camera's `known` block (app/scenario/camera_knowledge.hpp): what the user states is what
// the methods get, exactly, and nothing else (no value derived from fovy_deg or the image size); a
// bad block, and a method that needs a value no camera states, are exit 2 naming the file, the key
// (and the camera), with no output.
#include <gtest/gtest.h>

#include <filesystem>
#include <ostream>

#include "app/scenario/scenario.hpp"
#include "support_bad_input.hpp"
#include "support_cli.hpp"

namespace sm7::app {
namespace {

using testing::run_cli;
using testing::ScratchDir;
namespace fs = std::filesystem;

// The small valid scenario with `known` under its first camera (`front`), and `method` when given.
std::string with_known(const std::string& known, const std::string& method = "") {
  std::string yaml = testing::replace_once(
      testing::kSmallScenario, "    fovy_deg: 18\n    resolution_px: [640, 480]\n  - name: side",
      "    fovy_deg: 18\n    resolution_px: [640, 480]\n" + known + "\n  - name: side");
  if (!method.empty()) yaml = testing::replace_once(yaml, "seed: 3\n", "seed: 3\n" + method + "\n");
  return yaml;
}

TEST(CameraKnowledge, IsWhatTheFileStatesAndNothingElse) {
  const ScratchDir dir("known-values");
  const fs::path file =
      dir.write("known.yaml",
                with_known("    known: {focal_mm: 12.0, pixel_pitch_um: 7.4, principal_px: centre, "
                           "distance_mm: 2150}"));
  const Scenario s = load_scenario(file.string());
  const auto k = camera_knowledge(s);
  ASSERT_EQ(k.size(), 2u);
  EXPECT_EQ(k[0].name, "front");
  ASSERT_TRUE(k[0].focal_px && k[0].principal_px && k[0].distance_mm);
  // 12 mm over 7.4 µm pixels: 1621.62 px (not the simulated 240 / tan(9°) = 1515.30 px).
  EXPECT_NEAR(*k[0].focal_px, 12.0e3 / 7.4, 1e-9);
  // `centre`: ((640 - 1) / 2, (480 - 1) / 2), the pixel convention of core/gray_image.hpp.
  EXPECT_EQ(*k[0].principal_px, Eigen::Vector2d(319.5, 239.5));
  EXPECT_EQ(*k[0].distance_mm, 2150.0);
  // `side` states nothing: nothing is filled in from its fovy_deg or its image.
  EXPECT_EQ(k[1].name, "side");
  EXPECT_FALSE(k[1].focal_px);
  EXPECT_FALSE(k[1].principal_px);
  EXPECT_FALSE(k[1].distance_mm);

  const fs::path px = dir.write(
      "px.yaml", with_known("    known: {focal_px: 1480.5, principal_px: [322.25, 236]}"));
  const auto kp = camera_knowledge(load_scenario(px.string()));
  EXPECT_EQ(*kp[0].focal_px, 1480.5);
  EXPECT_EQ(*kp[0].principal_px, Eigen::Vector2d(322.25, 236.0));
  EXPECT_FALSE(kp[0].distance_mm);

  // A stated timing is the file's, whatever the camera's own (cameras[i].timing, the simulator's).
  const fs::path timed = dir.write(
      "timed.yaml",
      with_known("    timing: {exposure_ms: 4, latency_ms: 12}\n"
                 "    known: {timing: {exposure_ms: 3.5, line_time_us: 25, latency_ms: 10}}"));
  const Scenario st = load_scenario(timed.string());
  const auto kt = camera_knowledge(st);
  ASSERT_TRUE(kt[0].timing);
  EXPECT_EQ(kt[0].timing->exposure_ms, 3.5);
  EXPECT_EQ(kt[0].timing->line_time_us, 25.0);
  EXPECT_EQ(kt[0].timing->latency_ms, 10.0);
  EXPECT_FALSE(kt[1].timing);
  EXPECT_EQ(sensor_timing(st, 0).latency_ms, 12.0);
}

struct Case {
  const char* what;
  std::string yaml;
  const char* key;       // must appear in the message
  const char* expected;  // a fragment of the "expected ..." part
};
// What ctest's test list shows of a case (gtest prints a type it does not know as its bytes).
void PrintTo(const Case& c, std::ostream* os) {
  *os << c.what;
}

class KnowledgeErrors : public ::testing::TestWithParam<Case> {};

TEST_P(KnowledgeErrors, ExitTwoNamingFileAndKeyWithNoOutput) {
  const Case& c = GetParam();
  testing::expect_rejected("render", c.yaml, c.what, c.key, c.expected, "--step 0");
}

// A flattened scenario whose cameras state all it needs, but for what each case leaves out.
const std::string kBoth = "    known: {focal_px: 1500, principal_px: centre}";

INSTANTIATE_TEST_SUITE_P(
    Cli, KnowledgeErrors,
    ::testing::Values(
        Case{"not a map", with_known("    known: 1500"), "cameras[0].known", "a map of what"},
        Case{"unknown key", with_known("    known: {focal: 1500}"), "cameras[0].known.focal",
             "known keys (distance_mm, focal_mm, focal_px, pixel_pitch_um, principal_px, timing)"},
        Case{"timing not a map", with_known("    known: {timing: 5}"), "cameras[0].known.timing",
             "a map of the camera's timing as the user states it"},
        Case{"timing without its latency",
             with_known("    known: {timing: {exposure_ms: 2, line_time_us: 0}}"),
             "cameras[0].known.timing.latency_ms", "missing"},
        Case{"negative stated exposure",
             with_known("    known: {timing: {exposure_ms: -1, line_time_us: 0, latency_ms: 5}}"),
             "cameras[0].known.timing.exposure_ms", "[0, 10000] ms"},
        Case{"NaN stated line time",
             with_known("    known: {timing: {exposure_ms: 1, line_time_us: .nan, latency_ms: 5}}"),
             "cameras[0].known.timing.line_time_us", "a finite number"},
        Case{"unknown timing key",
             with_known("    known: {timing: {exposure_ms: 1, line_time_us: 0, latency_ms: 5, "
                        "frame_rate_hz: 30}}"),
             "cameras[0].known.timing.frame_rate_hz", "known keys"},
        Case{"focal in px and mm",
             with_known("    known: {focal_px: 1500, focal_mm: 15, pixel_pitch_um: 10}"),
             "cameras[0].known.focal_px", "either focal_px or focal_mm with pixel_pitch_um"},
        Case{"focal in mm without a pitch", with_known("    known: {focal_mm: 15}"),
             "cameras[0].known.focal_mm", "together with pixel_pitch_um"},
        Case{"pitch without a focal length", with_known("    known: {pixel_pitch_um: 10}"),
             "cameras[0].known.pixel_pitch_um", "together with focal_mm"},
        Case{"zero focal length", with_known("    known: {focal_px: 0}"),
             "cameras[0].known.focal_px", "(0"},
        Case{"negative pitch", with_known("    known: {focal_mm: 15, pixel_pitch_um: -10}"),
             "cameras[0].known.pixel_pitch_um", "(0"},
        Case{"NaN distance", with_known("    known: {distance_mm: .nan}"),
             "cameras[0].known.distance_mm", "a finite number"},
        Case{"principal point outside the image",
             with_known("    known: {principal_px: [700, 240]}"),
             "cameras[0].known.principal_px[0]", "[-0.5, 639.5]"},
        Case{"principal point of three values",
             with_known("    known: {principal_px: [320, 240, 1]}"),
             "cameras[0].known.principal_px", "[x, y] in pixels, or centre"},
        Case{"principal point a word", with_known("    known: {principal_px: middle}"),
             "cameras[0].known.principal_px", "[x, y] in pixels, or centre"},
        // flattened refuses a camera that states too little, naming it and the key.
        Case{"flattened without any knowledge of a camera", with_known(kBoth, "method: flattened"),
             "method", "cameras[1] ('side') states no known.principal_px"},
        Case{"flattened without a depth",
             with_known("    known: {principal_px: centre}", "method: flattened"), "method",
             "cameras[0] ('front') states neither known.distance_mm nor a focal length"}),
    [](const ::testing::TestParamInfo<Case>& param) {
      return testing::param_name(param.param.what);
    });

// A camera stating the distance alone, or the focal length alone, with the principal point, is
// enough for flattened; the option --method is refused like the key, naming the file.
TEST(CameraKnowledgeCli, FlattenedRunsOnWhatIsStatedAndRefusesOnTheCommandLineWhatIsNot) {
  const ScratchDir dir("known-method");
  const std::string side_known =
      "    resolution_px: [640, 480]\n    known: {distance_mm: 2200, principal_px: [318, 241]}\n";
  std::string enough = with_known(kBoth, "method: flattened");
  enough =
      testing::replace_once(enough, "    resolution_px: [640, 480]\ntarget", side_known + "target");
  const fs::path ok = dir.write("ok.yaml", enough);
  EXPECT_NO_THROW(load_scenario(ok.string()));

  const fs::path plain = dir.write("plain.yaml", testing::kSmallScenario);
  for (const std::string& command :
       {"run '" + plain.string() + "' --method flattened",
        "compare '" + plain.string() + "' --methods paper,flattened"}) {
    const auto r = run_cli(command + " -o '" + (dir / "out").string() + "'");
    EXPECT_EQ(r.exit_code, 2) << command << ": " << r.err;
    EXPECT_NE(r.err.find("cameras[0] ('front') states no known.principal_px"), std::string::npos)
        << r.err;
    EXPECT_NE(r.err.find(plain.string()), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir / "out")) << command;
  }
}

}  // namespace
}  // namespace sm7::app
