// `target.pixels: projection` makes the simulator's projection of the target an input of the
// controller: every file that reports a run says so (result.json, compare.json, a sweep's points
// and summary: target_pixels, target_pixels_ideal), and a run that detects the target says it did.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "support_bad_input.hpp"
#include "support_cli.hpp"

namespace sm7::app {
namespace {

using namespace testing;  // run_cli, ScratchDir, read_text, kSmallScenario
namespace fs = std::filesystem;
using Json = nlohmann::json;

TEST(TargetPixelsCli, EveryReportSaysWhetherTheTargetPixelsWereIdeal) {
  const ScratchDir dir("target-pixels");
  const std::string projection =
      replace_once(kSmallScenario, "  position_mm: [512.949, -243.686, 132.3]\n",
                   "  position_mm: [512.949, -243.686, 132.3]\n  pixels: projection\n");
  for (const bool ideal : {false, true}) {
    SCOPED_TRACE(ideal ? "projection" : "observed");
    const std::string tag = ideal ? "p" : "o";
    const fs::path scene = dir.write(tag + ".yaml", ideal ? projection : kSmallScenario);
    const fs::path run = dir / (tag + "_run"), compare = dir / (tag + "_compare");
    ASSERT_EQ(
        run_cli("run '" + scene.string() + "' --figures none -o '" + run.string() + "'").exit_code,
        0);
    ASSERT_EQ(run_cli("compare '" + scene.string() +
                      "' --methods paper --trials 1 --figures "
                      "none -o '" +
                      compare.string() + "'")
                  .exit_code,
              0);
    for (const fs::path& file : {run / "result.json", compare / "compare.json"}) {
      const Json doc = Json::parse(read_text(file));
      EXPECT_EQ(doc.at("target_pixels"), ideal ? "projection" : "observed") << file;
      EXPECT_EQ(doc.at("target_pixels_ideal"), ideal) << file;
    }
  }
  // A sweep over the key: each point's file and its summary record say which it was.
  dir.write("base.yaml", kSmallScenario);  // the spec's base scenario, beside it
  const fs::path spec =
      dir.write("spec.yaml",
                "scenario: base.yaml\nparameters:\n  - {key: target.pixels, values: [observed, "
                "projection]}\n");
  const fs::path out = dir / "sweep";
  const auto r = run_cli("sweep '" + spec.string() + "' --figures none -o '" + out.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Json summary = Json::parse(read_text(out / "summary.json"));
  ASSERT_EQ(summary.at("points").size(), 2u);
  for (int i = 0; i < 2; ++i) {
    const Json point =
        Json::parse(read_text(out / "points" / ("00000" + std::to_string(i) + ".json")));
    EXPECT_EQ(point.at("target_pixels_ideal"), i == 1);
    EXPECT_EQ(summary.at("points")[i].at("target_pixels"), i == 0 ? "observed" : "projection");
    EXPECT_EQ(summary.at("points")[i].at("target_pixels_ideal"), i == 1);
  }
}

}  // namespace
}  // namespace sm7::app
