// A trial whose method failed (status method_failed) is a failed trial in every file that reports
// it, never a number: result.json says its status and message with null placement, compare's
// files count it as not placed (statuses, trials_placed, empty or null means, the table's "-"), and
// the command's stderr line names the message and how many trials had it.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "app/infra/staged_output.hpp"
#include "app/report/compare_report.hpp"
#include "app/report/report.hpp"
#include "app/scenario/scenario.hpp"
#include "support_cli.hpp"
#include "support_csv.hpp"

namespace sm7::app {
namespace {

using namespace testing;  // ScratchDir, read_text, read_csv

TrialResult placed(int trial, double error_mm) {
  TrialResult t;
  t.trial = trial;
  t.status = controller::LoopStatus::kPlaced;
  t.placement = Placement{error_mm, error_mm * 1.5, {}, Eigen::Vector3d(1, 2, 3), {}};
  t.extra_moves = 2;
  t.extra_frames = 4;
  return t;
}

TrialResult failed(int trial, const std::string& message) {
  TrialResult t;
  t.method = "mylab";
  t.trial = trial;
  t.status = controller::LoopStatus::kMethodFailed;
  t.message = message;
  return t;
}

TEST(MethodFailedReports, ResultJsonHasTheStatusAndNoPlacement) {
  Scenario s;
  s.name = "small";
  s.method = {"mylab", {}};
  const nlohmann::json doc =
      result_document(s, {placed(0, 0.25), failed(1, "method 'mylab' threw: x")});
  const nlohmann::json& t = doc["trials"][1];
  EXPECT_EQ(t["status"], "method_failed");
  EXPECT_EQ(t["message"], "method 'mylab' threw: x");
  EXPECT_TRUE(t["placement_error_rms_mm"].is_null());
  EXPECT_TRUE(t["final_position_mm"].is_null());
  EXPECT_EQ(doc["summary"]["trials"], 2);
  EXPECT_EQ(doc["summary"]["trials_placed"], 1);
  EXPECT_EQ(doc["summary"]["placement_error_rms_mm"]["n"], 1);
  EXPECT_EQ(doc["summary"]["placement_error_rms_mm"]["mean"], 0.25);
}

TEST(MethodFailedReports, CompareCountsItAsNotPlaced) {
  const ScratchDir dir("method_failed_compare");
  CompareInput in;
  in.scenario = "small.yaml";
  in.trials = 2;
  in.methods = {"paper", "mylab"};
  in.conditions = {{"small", '-', 0, false}};
  const std::string crash = "method 'mylab' crashed: signal 11 (SIGSEGV)";
  in.results = {{{placed(0, 0.5), failed(0, crash)}, {placed(1, 0.7), failed(1, crash)}}};
  StagedOutput out(dir / "out", "compare");
  const CompareReport report = write_compare_outputs(out, in);
  out.commit();
  EXPECT_FALSE(report.all_placed);
  const nlohmann::json doc = nlohmann::json::parse(read_text(dir / "out" / "compare.json"));
  const nlohmann::json& m = doc["conditions"][0]["methods"][1];
  EXPECT_EQ(m["method"], "mylab");
  EXPECT_EQ(m["trials"], 2);
  EXPECT_EQ(m["trials_placed"], 0);
  EXPECT_EQ(m["statuses"], nlohmann::json({{"method_failed", 2}}));
  EXPECT_TRUE(m["placement_error_rms_mm"]["mean"].is_null());
  // No moves of the method's to count: null, not 0.
  EXPECT_TRUE(m["extra_moves_per_trial"].is_null());
  EXPECT_TRUE(m["extra_frames_per_trial"].is_null());
  // paper's row keeps its numbers: 2 placed, moves 2 per trial.
  EXPECT_EQ(doc["conditions"][0]["methods"][0]["trials_placed"], 2);
  EXPECT_EQ(doc["conditions"][0]["methods"][0]["extra_moves_per_trial"], 2.0);
  const std::vector<CsvRow> csv = read_csv(dir / "out" / "compare.csv");
  ASSERT_EQ(csv.size(), 2u);
  EXPECT_EQ(csv[1].at("trials_placed"), "0");
  EXPECT_EQ(csv[1].at("placement_error_rms_mean_mm"), "");
  EXPECT_EQ(csv[1].at("extra_moves_mean"), "");
  // The table's row: 0 of 2 placed, no mean, no moves.
  EXPECT_NE(report.table.find("mylab                      0/2    - ± -   -/-"), std::string::npos)
      << report.table;
}

TEST(MethodFailedReports, StderrNamesEachMessageWithItsCount) {
  EXPECT_EQ(method_failures_text({failed(0, "A"), placed(1, 0.1), failed(2, "B"), failed(3, "A")}),
            "sm7sim: 2 trials failed: A\nsm7sim: 1 trial failed: B\n");
  EXPECT_EQ(method_failures_text({placed(0, 0.1)}), "");
}

}  // namespace
}  // namespace sm7::app
