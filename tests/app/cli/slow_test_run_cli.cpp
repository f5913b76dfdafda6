// `sm7sim run` end to end through the CLI: outputs, their consistency, and identical results for
// --jobs 1 and --jobs 2.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <sstream>

#include "controller/sm7_kinematics.hpp"
#include "core/seeds.hpp"
#include "support_cli.hpp"

namespace sm7::app {
namespace {

using namespace testing;  // run_cli, ScratchDir, read_text, kPaperScene
namespace fs = std::filesystem;

TEST(RunCli, WritesResultsStepsAndFigure) {
  const ScratchDir dir("run");
  const auto r =
      run_cli("run '" + kPaperScene + "' --trials 2 -o '" + (dir / "out").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json result = nlohmann::json::parse(read_text(dir / "out/result.json"));
  ASSERT_EQ(result["trials"].size(), 2u);
  for (const auto& t : result["trials"]) {
    ASSERT_EQ(t["status"], "placed");
    // Equation (9) from the reported final position and target, recomputed here.
    const Eigen::Vector3d final_mm(t["final_position_mm"][0], t["final_position_mm"][1],
                                   t["final_position_mm"][2]);
    const Eigen::Vector3d target_mm(t["target_mm"][0], t["target_mm"][1], t["target_mm"][2]);
    const Eigen::Vector3d e = final_mm - target_mm;
    EXPECT_NEAR(t["placement_error_rms_mm"].get<double>(), std::sqrt(e.squaredNorm() / 3.0), 1e-12);
    EXPECT_NEAR(t["placement_error_euclid_mm"].get<double>(), e.norm(), 1e-12);
    // The final position is equation (1) of the reported final joints.
    const auto& q = t["final_joints"];
    const controller::JointSet j{q["theta1_deg"].get<double>() * M_PI / 180,
                                 q["theta2_deg"].get<double>() * M_PI / 180, q["d3_mm"],
                                 q["theta4_deg"].get<double>() * M_PI / 180};
    EXPECT_LE((controller::forward_kinematics(j) - final_mm).norm(), 1e-9);
    // A broken loop misses by centimetres; the camera-space method with perspective cameras places
    // P to about half a millimetre here, so 2 mm flags a regression without being tuned to a value.
    EXPECT_LT(t["placement_error_euclid_mm"].get<double>(), 2.0);
    ASSERT_EQ(t["cameras"].size(), 3u);
    for (const auto& c : t["cameras"]) {
      EXPECT_EQ(c["C"].size(), 6u);
      EXPECT_EQ(c["samples_used"], 21);
      EXPECT_TRUE(c["missing_steps"].empty());
      EXPECT_GT(c["fit_rms_px"].get<double>(), 0.0);
    }
    EXPECT_EQ(t["target_estimate_by_step_mm"].size(), 21u);
  }
  EXPECT_EQ(result["summary"]["trials_placed"], 2);
  // steps.csv: a header and one row per trial, step and camera.
  std::istringstream csv(read_text(dir / "out/steps.csv"));
  std::string line;
  int rows = -1;
  while (std::getline(csv, line)) ++rows;
  EXPECT_EQ(rows, 2 * 21 * 3);
  EXPECT_TRUE(fs::exists(dir / "out/tracks_data.csv"));
  EXPECT_TRUE(fs::exists(dir / "out/tracks.png"));
}

TEST(RunCli, JobsDoNotChangeTheResults) {
  const ScratchDir dir("jobs");
  const auto one =
      run_cli("run '" + kPaperScene + "' --trials 3 --jobs 1 -o '" + (dir / "one").string() + "'");
  const auto two =
      run_cli("run '" + kPaperScene + "' --trials 3 --jobs 2 -o '" + (dir / "two").string() + "'");
  ASSERT_EQ(one.exit_code, 0) << one.err;
  ASSERT_EQ(two.exit_code, 0) << two.err;
  EXPECT_EQ(read_text(dir / "one/result.json"), read_text(dir / "two/result.json"));
  EXPECT_EQ(read_text(dir / "one/steps.csv"), read_text(dir / "two/steps.csv"));
  // And the trials differ from each other: the seed reaches the sensor noise.
  const nlohmann::json r = nlohmann::json::parse(read_text(dir / "one/result.json"));
  EXPECT_NE(r["trials"][0]["placement_error_rms_mm"], r["trials"][1]["placement_error_rms_mm"]);
  // Seeds are strings of decimal digits (64-bit: a JSON number would lose digits above 2^53): the
  // scenario's, and each trial's derive_seed(scenario seed, {trial}).
  ASSERT_TRUE(r["seed"].is_string()) << r["seed"];
  const std::uint64_t seed = std::stoull(r["seed"].get<std::string>());
  for (std::uint64_t k = 0; k < 3; ++k) {
    ASSERT_TRUE(r["trials"][k]["seed"].is_string());
    EXPECT_EQ(r["trials"][k]["seed"].get<std::string>(), std::to_string(derive_seed(seed, {k})));
  }
}

TEST(RunCli, SameSeedSameNumbersOtherSeedOtherNumbers) {
  const ScratchDir dir("seed");
  const auto a = run_cli("run '" + kPaperScene + "' --seed 5 -o '" + (dir / "a").string() + "'");
  const auto b = run_cli("run '" + kPaperScene + "' --seed 5 -o '" + (dir / "b").string() + "'");
  const auto c = run_cli("run '" + kPaperScene + "' --seed 6 -o '" + (dir / "c").string() + "'");
  ASSERT_EQ(a.exit_code, 0) << a.err;
  EXPECT_EQ(read_text(dir / "a/result.json"), read_text(dir / "b/result.json"));
  EXPECT_NE(read_text(dir / "a/steps.csv"), read_text(dir / "c/steps.csv"));
}

}  // namespace
}  // namespace sm7::app
