// A plug-in's method that throws or segfaults fails its own trials, never the command: `compare`
// (jobs 1, a worker since the methods are not built in, and 2), `run` and `paper` return (exit 1:
// not every trial placed) and `sweep` (exit 0, as for any unplaced trial), name each failure on
// stderr, write method_failed with the message in their files and count the trials as not placed,
// and the paper method's numbers beside them are those of a compare of paper alone.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "support_cli.hpp"

namespace sm7::app {
namespace {

using namespace testing;  // run_cli, ScratchDir, read_text, single_quoted
namespace fs = std::filesystem;
using Json = nlohmann::json;

const fs::path kPlugin = fs::path(SM7_TEST_PLUGIN_DIR) / "libfailing.so";
const std::string kMinimal = std::string(SM7_SOURCE_DIR) + "/scenes/examples/minimal.yaml";
const std::string kCrashed = "method 'failing_segfaults' crashed: signal 11 (SIGSEGV)";
const std::string kThrew = "method 'failing_throws' threw: the samples disagree";

TEST(PluginFailureCli, CompareKeepsThePapersNumbersAndNamesTheFailures) {
  const ScratchDir dir("plugin-failure-compare");
  const auto alone =
      run_cli("compare " + single_quoted(kMinimal) +
              " --methods paper --trials 2 --figures none -o " + single_quoted(dir / "alone"));
  ASSERT_EQ(alone.exit_code, 0) << alone.err;
  const Json paper =
      Json::parse(read_text(dir / "alone/compare.json"))["conditions"][0]["methods"][0];
  for (const char* jobs : {"1", "2"}) {
    const fs::path out = dir / (std::string("jobs") + jobs);
    const auto r =
        run_cli("compare " + single_quoted(kMinimal) + " --plugin " + single_quoted(kPlugin) +
                " --methods paper,failing_segfaults,failing_throws --trials 2 "
                "--figures none --jobs " +
                jobs + " -o " + single_quoted(out));
    SCOPED_TRACE(std::string("jobs ") + jobs);
    ASSERT_EQ(r.exit_code, 1) << r.err;  // not every trial placed; the command itself finished
    EXPECT_NE(r.err.find("sm7sim: 2 trials failed: " + kCrashed + "\n"), std::string::npos)
        << r.err;
    EXPECT_NE(r.err.find("sm7sim: 2 trials failed: " + kThrew + "\n"), std::string::npos) << r.err;
    const Json ms = Json::parse(read_text(out / "compare.json"))["conditions"][0]["methods"];
    ASSERT_EQ(ms.size(), 3u);
    EXPECT_EQ(ms[0], paper);  // every statistic, to the bit
    for (int m : {1, 2}) {
      EXPECT_EQ(ms[m]["trials_placed"], 0);
      EXPECT_EQ(ms[m]["statuses"], Json({{"method_failed", 2}}));
    }
  }
}

TEST(PluginFailureCli, RunWritesTheFailedTrials) {
  const ScratchDir dir("plugin-failure-run");
  const auto r = run_cli("run " + single_quoted(kMinimal) + " --plugin " + single_quoted(kPlugin) +
                         " --method failing_segfaults --trials 2 --figures none -o " +
                         single_quoted(dir / "out"));
  ASSERT_EQ(r.exit_code, 1) << r.err;
  const Json doc = Json::parse(read_text(dir / "out/result.json"));
  ASSERT_EQ(doc["trials"].size(), 2u);
  for (const Json& t : doc["trials"]) {
    EXPECT_EQ(t["status"], "method_failed");
    EXPECT_EQ(t["message"], kCrashed);
    EXPECT_TRUE(t["placement_error_rms_mm"].is_null());
  }
  EXPECT_EQ(doc["summary"]["trials_placed"], 0);
}

TEST(PluginFailureCli, ASweepsRowsAndSummaryCountTheFailedTrials) {
  const ScratchDir dir("plugin-failure-sweep");
  fs::copy_file(kPlugin, dir / "libfailing.so");
  dir.write("base.yaml", read_text(kMinimal) + "\nplugins: [libfailing.so]\n");
  const fs::path spec =
      dir.write("spec.yaml",
                "scenario: base.yaml\ntrials: 2\n"
                "parameters:\n  - {key: method, values: [paper, failing_segfaults]}\n");
  const auto r =
      run_cli("sweep " + single_quoted(spec) + " --figures none -o " + single_quoted(dir / "out"));
  // A sweep's exit does not depend on placement (as for any trial that did not place).
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("sm7sim: 2 trials failed: " + kCrashed + "\n"), std::string::npos) << r.err;
  const std::string rows = read_text(dir / "out/sweep.csv");
  EXPECT_NE(rows.find(",method_failed,,,,,,," + kCrashed + "\n"), std::string::npos) << rows;
  const Json summary = Json::parse(read_text(dir / "out/summary.json"));
  ASSERT_EQ(summary.at("points").size(), 2u);
  EXPECT_EQ(summary["points"][1].at("trials_placed"), 0) << summary["points"][1];
}

TEST(PluginFailureCli, PapersTableCountsTheFailedTrials) {
  const ScratchDir dir("plugin-failure-paper");
  const auto r = run_cli("paper --plugin " + single_quoted(kPlugin) +
                         " --method failing_throws --trials 1 --figures none -o " +
                         single_quoted(dir / "out"));
  ASSERT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("sm7sim: 15 trials failed: " + kThrew + "\n"), std::string::npos) << r.err;
  const Json doc = Json::parse(read_text(dir / "out/no_obstacle/result.json"));
  EXPECT_EQ(doc["trials"][0]["status"], "method_failed");
  EXPECT_EQ(doc["summary"]["trials_placed"], 0);
}

}  // namespace
}  // namespace sm7::app
