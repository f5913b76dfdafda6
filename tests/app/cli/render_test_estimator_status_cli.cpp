// The estimators' own statuses reach result.json through the rig and the report: a residual bound
// the paper's models cannot meet (controller.max_residual_px) gives residual_above_bound and no
// command; a trajectory at one height (planar samples) gives every camera an ambiguous fit.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "support_cli.hpp"

namespace sm7::app {
namespace {

using namespace testing;  // run_cli, ScratchDir, read_text
namespace fs = std::filesystem;

const std::string kCameras =
    "cameras:\n"
    "  - {name: front, position_mm: [2650, -50, 800], look_at_mm: [450, -50, 200], fovy_deg: 18, "
    "resolution_px: [640, 480]}\n"
    "  - {name: side, position_mm: [2300, 900, 700], look_at_mm: [450, -50, 200], fovy_deg: 18, "
    "resolution_px: [640, 480]}\n"
    "target:\n"
    "  position_mm: [512.949, -243.686, 132.3]\n";

nlohmann::json run_scenario(const ScratchDir& dir, const std::string& yaml, int expected_exit) {
  const fs::path file = dir.write("scene.yaml", yaml);
  const auto r = run_cli("run '" + file.string() + "' --figures none -o '" +
                         (dir / "out").string() + "'");
  EXPECT_EQ(r.exit_code, expected_exit) << r.err;
  // One trial (the default) in the summary line's words: "N/1 trial placed", never "1 trials".
  EXPECT_NE(r.out.find("/1 trial placed;"), std::string::npos) << r.out;
  return nlohmann::json::parse(read_text(dir / "out/result.json"));
}

TEST(EstimatorStatusCli, AResidualAboveTheScenariosBoundIsReported) {
  const ScratchDir dir("status-residual");
  // The orthographic models of perspective cameras leave ~0.1-1 px at the target: 0.001 px is
  // more than they can meet.
  const nlohmann::json result = run_scenario(
      dir,
      kCameras +
          "trajectory:\n  start: {theta1_deg: 40, theta2_deg: -95, d3_mm: 40, theta4_deg: 55}\n"
          "  approach_mm: [510, -240, 135]\n"
          "controller:\n  max_residual_px: 0.001\n",
      1);
  const auto& t = result["trials"][0];
  EXPECT_EQ(t["status"], "estimator_failed");
  EXPECT_EQ(t["target_estimate_status"], "residual_above_bound");
  EXPECT_GT(t["target_residual_rms_px"].get<double>(), 0.001);
  for (const auto& c : t["cameras"]) EXPECT_EQ(c["fit_status"], "converged");
}

TEST(EstimatorStatusCli, PlanarSamplesGiveAmbiguousFits) {
  const ScratchDir dir("status-planar");
  // d3 fixed: every F at one height.
  const nlohmann::json result = run_scenario(
      dir,
      kCameras +
          "trajectory:\n  joints:\n"
          "    - {theta1_deg: 40, theta2_deg: -95, d3_mm: 140, theta4_deg: 55}\n"
          "    - {theta1_deg: 30, theta2_deg: -85, d3_mm: 140, theta4_deg: 55}\n"
          "    - {theta1_deg: 20, theta2_deg: -90, d3_mm: 140, theta4_deg: 55}\n"
          "    - {theta1_deg: 10, theta2_deg: -70, d3_mm: 140, theta4_deg: 55}\n"
          "    - {theta1_deg: 0, theta2_deg: -80, d3_mm: 140, theta4_deg: 55}\n",
      1);
  const auto& t = result["trials"][0];
  EXPECT_EQ(t["status"], "too_few_cameras");
  ASSERT_EQ(t["cameras"].size(), 2u);
  for (const auto& c : t["cameras"]) {
    EXPECT_EQ(c["fit_status"], "ambiguous");
    EXPECT_TRUE(c["C"].is_null());
  }
}

}  // namespace
}  // namespace sm7::app
