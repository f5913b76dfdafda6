// `sm7sim compare` end to end through the CLI on the paper's scene with the last two steps hidden
// (region B type 2): the same files for --jobs 1 and 2 but timing.json, each method's numbers
// those of `run` with that method (the observations are shared, a method's result is its own), the
// refinement looks counted and hidden when the obstacle says so.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "support_cli.hpp"

namespace sm7::app {
namespace {

using namespace testing;  // run_cli, ScratchDir, read_text, kPaperScene
namespace fs = std::filesystem;
using Json = nlohmann::json;

std::string scene_with_obstacle(bool hides_refinement) {
  std::string text = read_text(kPaperScene);
  text += "\nobstacles:\n  - {region: B, type: 2, hides_refinement: " +
          std::string(hides_refinement ? "true" : "false") + "}\n";
  return text;
}

TEST(CompareCli, SameFilesForAnyJobsAndEachMethodAsRunGivesIt) {
  const ScratchDir dir("compare");
  const fs::path scene = dir.write("b2.yaml", scene_with_obstacle(false));
  const std::string methods = "paper,refine:rounds=2,weight=5,weighted";
  for (const char* jobs : {"1", "2"}) {
    const auto r = run_cli("compare '" + scene.string() + "' --methods " + methods +
                           " --trials 2 --figures none --jobs " + jobs + " -o '" +
                           (dir / ("j" + std::string(jobs))).string() + "'");
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  for (const char* f : {"compare.json", "compare.csv", "compare_region_A_data.csv"}) {
    EXPECT_EQ(read_text(dir / "j1" / f), read_text(dir / "j2" / f)) << f;
  }
  // timing.json: a wall time per method, named quantity, statistic, unit (docs/names.md), with
  // total = mean x trials.
  const Json timing = Json::parse(read_text(dir / "j1/timing.json"));
  for (const Json& m : timing.at("conditions").at(0).at("methods")) {
    EXPECT_GE(m.at("wall_max_s").get<double>(), m.at("wall_mean_s").get<double>()) << m;
    EXPECT_NEAR(m.at("wall_total_s").get<double>(), 2.0 * m.at("wall_mean_s").get<double>(), 1e-12)
        << m;
  }
  const Json doc = Json::parse(read_text(dir / "j1/compare.json"));
  ASSERT_EQ(doc["conditions"].size(), 1u);
  const Json& ms = doc["conditions"][0]["methods"];
  ASSERT_EQ(ms.size(), 3u);
  EXPECT_EQ(ms[1]["method"], "refine:rounds=2,weight=5");
  EXPECT_EQ(ms[0]["extra_moves_per_trial"], 0.0);
  EXPECT_GT(ms[1]["extra_moves_per_trial"].get<double>(), 0.0);
  EXPECT_LE(ms[1]["extra_moves_per_trial"].get<double>(), 2.0);
  EXPECT_EQ(ms[1]["extra_frames_per_trial"].get<double>(),
            3.0 * ms[1]["extra_moves_per_trial"].get<double>());
  // No wall time in compare.json: only in timing.json.
  EXPECT_EQ(read_text(dir / "j1/compare.json").find("wall"), std::string::npos);

  // Each method alone through `run` gives the same placement errors: its result does not depend
  // on the other methods.
  for (size_t m = 0; m < 3; ++m) {
    const std::string name = ms[m]["method"];
    const fs::path out = dir / ("run" + std::to_string(m));
    const auto r = run_cli("run '" + scene.string() + "' --trials 2 --figures none --method '" +
                           name + "' -o '" + out.string() + "'");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const Json run = Json::parse(read_text(out / "result.json"));
    std::vector<double> e;
    for (const auto& t : run["trials"]) e.push_back(t["placement_error_rms_mm"]);
    const Json& s = ms[m]["placement_error_rms_mm"];
    EXPECT_EQ(s["min"].get<double>(), std::min(e[0], e[1])) << name;
    EXPECT_EQ(s["max"].get<double>(), std::max(e[0], e[1])) << name;
    if (name != "paper") {
      EXPECT_EQ(run["method"], name);
      EXPECT_EQ(run["trials"][0]["method"], name);
    } else {
      EXPECT_FALSE(run.contains("method"));
    }
  }
}

TEST(CompareCli, HiddenRefinementLooksAddNoSamples) {
  // With the looks hidden refine sees nothing new: its final command is paper's to the joint
  // estimator's stopping rule (it restarts from the look's pose: measured 1e-9 deg), and the
  // placement differs only by where the servo settles from there (under 0.002 mm).
  const ScratchDir dir("compare-hidden");
  const fs::path scene = dir.write("b2h.yaml", scene_with_obstacle(true));
  const auto r = run_cli("compare '" + scene.string() +
                         "' --methods paper,refine --trials 1 --figures none -o '" +
                         (dir / "out").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Json doc = Json::parse(read_text(dir / "out/compare.json"));
  const Json& c = doc["conditions"][0];
  EXPECT_TRUE(c["hides_refinement"].get<bool>());
  // A scenario's condition takes its obstacle's region and type, and is charted with region B.
  EXPECT_EQ(c["region"], "B");
  EXPECT_EQ(c["type"], 2);
  EXPECT_TRUE(fs::is_regular_file(dir / "out/compare_region_B_data.csv"));
  EXPECT_FALSE(fs::exists(dir / "out/compare_region_A_data.csv"));
  EXPECT_NEAR(c["methods"][0]["placement_error_rms_mm"]["mean"].get<double>(),
              c["methods"][1]["placement_error_rms_mm"]["mean"].get<double>(), 0.002);
  EXPECT_GE(c["methods"][1]["extra_moves_per_trial"].get<double>(), 1.0);
  Json command[2];
  for (int m = 0; m < 2; ++m) {
    const fs::path out = dir / ("run" + std::to_string(m));
    const auto rr = run_cli("run '" + scene.string() + "' --figures none --method " +
                            (m ? "refine" : "paper") + " -o '" + out.string() + "'");
    ASSERT_EQ(rr.exit_code, 0) << rr.err;
    command[m] = Json::parse(read_text(out / "result.json"))["trials"][0]["final_command"];
  }
  for (const char* k : {"theta1_deg", "theta2_deg", "d3_mm", "theta4_deg"}) {
    EXPECT_NEAR(command[0][k].get<double>(), command[1][k].get<double>(), 1e-7) << k;
  }
}

TEST(CompareCli, BadInputExitsTwoWithNothingWritten) {
  const ScratchDir dir("compare-bad");
  for (const std::string& args : std::vector<std::string>{
           "compare --paper '" + kPaperScene + "' --methods paper", "compare --methods paper",
           "compare --paper --methods paper,paper", "compare --paper --methods ''"}) {
    const auto r = run_cli(args + " -o '" + (dir / "out").string() + "'");
    EXPECT_EQ(r.exit_code, 2) << args << ": " << r.err;
    EXPECT_FALSE(fs::exists(dir / "out")) << args;
  }
}

}  // namespace
}  // namespace sm7::app
