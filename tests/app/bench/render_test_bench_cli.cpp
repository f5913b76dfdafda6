// `sm7sim bench` and its gate: a baseline written by this build passes against this build, and a
// baseline with better numbers than the build (accuracy, or time) makes the command exit 1, and a
// baseline of another suite (trials, seed, method, scenario, conditions) is refused with exit 2.
// One condition and one trial keep it short; the suite's logic is the same for all of them.
#include <gtest/gtest.h>

#include <fstream>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "support_cli.hpp"

namespace sm7::app {
namespace {

using testing::read_text;
using testing::run_cli;
using testing::ScratchDir;
using Json = nlohmann::ordered_json;

const std::string kQuick = " --conditions no_obstacle --trials 1";

// One baseline for the suite of tests (each bench run renders a whole trial).
class BenchCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = std::make_unique<ScratchDir>("bench");
    const auto r = run_cli("bench -o '" + (*dir_ / "first").string() + "' --baseline '" +
                           baseline().string() + "' --update-baseline" + kQuick);
    first_exit_ = r.exit_code;
    first_log_ = r.out + r.err;
    if (r.exit_code == 0) base_ = Json::parse(read_text(baseline()));
  }
  static void TearDownTestSuite() { dir_.reset(); }
  void SetUp() override { ASSERT_EQ(first_exit_, 0) << first_log_; }
  static std::filesystem::path baseline() { return *dir_ / "baseline.json"; }
  // Runs the gated command against `doc` written as a baseline file.
  static testing::CliResult gate(const Json& doc, const std::string& name) {
    const std::filesystem::path path = dir_->write(name + ".json", doc.dump(2));
    return run_cli("bench -o '" + (*dir_ / name).string() + "' --baseline '" + path.string() + "'" +
                   kQuick);
  }
  static std::unique_ptr<ScratchDir> dir_;
  static Json base_;
  static int first_exit_;
  static std::string first_log_;
};
std::unique_ptr<ScratchDir> BenchCli::dir_;
Json BenchCli::base_;
int BenchCli::first_exit_ = -1;
std::string BenchCli::first_log_;

TEST_F(BenchCli, WritesTheMetricsOfEveryCondition) {
  const Json b = Json::parse(read_text(*dir_ / "first/bench.json"));
  ASSERT_EQ(b["conditions"].size(), 1u);
  const Json& c = b["conditions"][0];
  EXPECT_EQ(c["condition"], "no_obstacle");
  EXPECT_EQ(c["trials_placed"], 1);
  // What trial 0 of the paper's cell measures (2026-12-21: placement 0.5240 mm, fit max 0.2139 px,
  // detector centre error max 0.1940 px), held to that plus 10 %: the gate (bench/baseline.json)
  // holds the exact values, this that the command reports the right quantities.
  EXPECT_LT(c["placement_error_rms_mm"]["mean"].get<double>(), 0.58);
  EXPECT_LT(c["fit_rms_px"]["max"].get<double>(), 0.24);
  EXPECT_LT(c["detector_centre_error_px"]["max"].get<double>(), 0.22);
  // The timers: each stage was timed (a stage whose timer is not wired reads 0), and the parts
  // computed as differences of nested timers (the loop's own work, ground truth, the rest of the
  // trial) are not negative: no stage is counted twice or outside the timer that holds it. The
  // parts add up to the trial (a field written from the wrong timer would not).
  const Json& t = c["time_per_trial_s"];
  for (const char* part : {"physics", "rendering", "sensor_model", "detection"})
    EXPECT_GT(t[part].get<double>(), 0.0) << part;
  for (const char* part : {"estimation", "ground_truth", "other"})
    EXPECT_GE(t[part].get<double>(), 0.0) << part;
  double sum = 0.0;
  for (const char* part :
       {"physics", "rendering", "sensor_model", "detection", "estimation", "ground_truth", "other"})
    sum += t[part].get<double>();
  EXPECT_NEAR(sum, t["total"].get<double>(), 1e-9 * t["total"].get<double>());
  EXPECT_NEAR(c["frames_per_second"].get<double>(),
              c["frames_per_trial"].get<double>() / t["total"].get<double>(),
              1e-9 * c["frames_per_second"].get<double>());
  EXPECT_GT(b["reference_workload_s"].get<double>(), 0.0);
}

TEST_F(BenchCli, PassesAgainstItsOwnBaseline) {
  const auto r = gate(base_, "same");
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  // Deterministic: the accuracy is the same to the last bit.
  const Json again = Json::parse(read_text(*dir_ / "same/bench.json"));
  for (const char* key :
       {"placement_error_rms_mm", "fit_rms_px", "detector_centre_error_px", "detections"}) {
    EXPECT_EQ(again["conditions"][0][key], base_["conditions"][0][key]) << key;
  }
}

TEST_F(BenchCli, FailsWhenTheBaselinePlacedBetter) {
  Json better = base_;
  auto& e = better["conditions"][0]["placement_error_rms_mm"];
  e["mean"] = e["mean"].get<double>() * 0.9;
  const auto r = gate(better, "better_placement");
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_NE(r.out.find("REGRESSION"), std::string::npos) << r.out;
}

TEST_F(BenchCli, FailsWhenTheBaselineDetectedMoreAccurately) {
  Json better = base_;
  auto& e = better["conditions"][0]["detector_centre_error_px"];
  e["mean"] = e["mean"].get<double>() * 0.9;
  EXPECT_EQ(gate(better, "better_detector").exit_code, 1);
}

TEST_F(BenchCli, FailsWhenTheBaselineWasFarFaster) {
  Json faster = base_;
  auto& t = faster["conditions"][0]["time_ratio"];
  t = t.get<double>() / 10.0;  // beyond the stated factor on any machine
  const auto r = gate(faster, "faster");
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_NE(r.out.find("SLOWER"), std::string::npos) << r.out;
}

// A baseline gates only the suite it measured: another number of trials, seed, method, scenario or
// list of conditions is refused (exit 2), naming the baseline file and what differs, and nothing is
// written.
TEST_F(BenchCli, ABaselineOfAnotherSuiteIsBadInput) {
  struct Case {
    const char* name;
    std::function<void(Json&)> change;
    std::vector<std::string> said;  // what the message must name besides the file
  };
  const std::vector<Case> cases{
      {"trials",
       [](Json& d) { d["suite"]["trials_per_condition"] = 5; },
       {"suite.trials_per_condition", "5"}},
      {"seed", [](Json& d) { d["suite"]["seed"] = "1"; }, {"suite.seed"}},
      {"method", [](Json& d) { d["suite"]["method"] = "flattened"; }, {"suite.method"}},
      {"scenario",
       [](Json& d) { d["suite"]["scenario"] = "scenes/examples/minimal.yaml"; },
       {"suite.scenario"}},
      {"conditions",
       [](Json& d) { d["suite"]["conditions"].push_back("B_type_3"); },
       {"suite.conditions", "this run lacks B_type_3"}},
      // The measured list itself, where a file's header and its list disagree.
      {"measured",
       [](Json& d) {
         Json extra = d["conditions"][0];
         extra["condition"] = "B_type_3";
         d["conditions"].push_back(extra);
       },
       {"condition 'B_type_3'"}},
      {"condition_trials",
       [](Json& d) { d["conditions"][0]["trials"] = 2; },
       {"condition no_obstacle", "2 trials"}},
  };
  for (const auto& c : cases) {
    Json other = base_;
    c.change(other);
    const auto r = gate(other, std::string("other_") + c.name);
    EXPECT_EQ(r.exit_code, 2) << c.name << "\n" << r.out << r.err;
    EXPECT_NE(r.err.find((*dir_ / (std::string("other_") + c.name + ".json")).string()),
              std::string::npos)
        << c.name << ": " << r.err;
    for (const auto& s : c.said)
      EXPECT_NE(r.err.find(s), std::string::npos) << c.name << ": " << r.err;
    EXPECT_FALSE(std::filesystem::exists(*dir_ / (std::string("other_") + c.name) / "bench.json"))
        << c.name;
  }
}

// The committed baseline against a run of one of its conditions (the same trials, seed and method):
// refused, not "gate passed".
TEST(BenchCliArgs, APartialRunAgainstTheCommittedBaselineIsRefused) {
  const ScratchDir dir("bench_partial");
  const std::string baseline = std::string(SM7_SOURCE_DIR) + "/bench/baseline.json";
  const auto r = run_cli("bench -o '" + (dir / "o").string() +
                         "' --conditions B_type_3 --trials 3 --baseline '" + baseline + "'");
  EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
  EXPECT_EQ(r.out.find("gate passed"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find(baseline), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("suite.conditions"), std::string::npos) << r.err;
  EXPECT_NE(
      r.err.find("this run lacks no_obstacle, A_type_3, A_type_7, A_type_11, B_type_1, B_type_2"),
      std::string::npos)
      << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "o/bench.json"));
}

TEST(BenchCliArgs, UnknownConditionIsBadInput) {
  const ScratchDir dir("bench_args");
  EXPECT_EQ(run_cli("bench -o '" + (dir / "o").string() + "' --conditions nowhere").exit_code, 2);
  EXPECT_FALSE(std::filesystem::exists(dir / "o/bench.json"));
}

}  // namespace
}  // namespace sm7::app
