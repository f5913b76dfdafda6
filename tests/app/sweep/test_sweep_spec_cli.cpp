// `sm7sim sweep` refuses a bad spec before any work: exit 2, a message naming the file, the line
// where there is one and the key, and no output folder.
#include <gtest/gtest.h>

#include <filesystem>

#include "support_cli.hpp"

namespace sm7::app {
namespace {

using namespace testing;  // run_cli, ScratchDir, kPaperScene
namespace fs = std::filesystem;

struct Refusal {
  std::string name, spec, expected[3];  // what the message must hold (empty: nothing more)
};

void expect_refused(const Refusal& c) {
  const ScratchDir dir("sweep_spec");
  const fs::path spec = dir.write("study.yaml", c.spec);
  const auto r =
      run_cli("sweep '" + spec.string() + "' -o '" + (dir / "out").string() + "' --figures none");
  EXPECT_EQ(r.exit_code, 2) << c.name << "\n" << r.err;
  EXPECT_NE(r.err.find(spec.string()), std::string::npos) << c.name << "\n" << r.err;
  for (const auto& e : c.expected)
    if (!e.empty()) {
      EXPECT_NE(r.err.find(e), std::string::npos) << c.name << ": " << e << "\n" << r.err;
    }
  EXPECT_FALSE(fs::exists(dir / "out")) << c.name;
}

const std::string kHead = "scenario: " + kPaperScene + "\n";

TEST(SweepSpecCli, RefusesEachBadSpecNamingTheKey) {
  const std::vector<Refusal> cases = {
      {"duplicate key",
       kHead + "trials: 1\ntrials: 2\nparameters:\n  - {key: method, values: [paper]}\n",
       {":3:", "trials", "each key once"}},
      {"unknown key",
       kHead + "trails: 1\nparameters:\n  - {key: method, values: [paper]}\n",
       {":2:", "trails", "one of the known keys"}},
      {"unknown key of a parameter",
       kHead + "parameters:\n  - {key: method, values: [paper], step: 1}\n",
       {"parameters[0].step", "one of the known keys", ""}},
      {"NaN",
       kHead + "parameters:\n  - {key: 'trajectory.approach_mm[2]', range: [.nan, 150]}\n"
               "random_points: 2\n",
       {"parameters[0].range[0]", "a finite number", ""}},
      {"overflow",
       kHead + "trials: 99999999999999999999\nparameters:\n  - {key: method, values: [paper]}\n",
       {":2:", "trials", "a whole number"}},
      {"too many trials",
       kHead + "trials: 0\nparameters:\n  - {key: method, values: [paper]}\n",
       {"trials", "[1, 10000]", ""}},
      {"empty grid",
       kHead + "parameters:\n  - {key: 'trajectory.approach_mm[2]', values: []}\n",
       {":3:", "parameters[0].values", "at least one value"}},
      {"bad range",
       kHead + "parameters:\n  - {key: 'trajectory.approach_mm[2]', range: [150, 140]}\n"
               "random_points: 2\n",
       {"parameters[0].range", "lo < hi", ""}},
      {"range without random_points",
       kHead + "parameters:\n  - {key: 'trajectory.approach_mm[2]', range: [140, 150]}\n",
       {"random_points", "missing", ""}},
      {"random_points without a range",
       kHead + "random_points: 3\nparameters:\n  - {key: method, values: [paper]}\n",
       {"random_points", "no parameter has a range", ""}},
      {"values and range",
       kHead + "parameters:\n  - {key: method, values: [paper], range: [1, 2]}\nrandom_points: 1\n",
       {"parameters[0]", "either values", ""}},
      {"malformed path",
       kHead + "parameters:\n  - {key: 'trajectory..approach_mm', values: [1]}\n",
       {"parameters[0].key", "a scenario key path", ""}},
      {"path naming no key",
       kHead + "parameters:\n  - {key: trajectory.aproach_mm, values: [[510, -240, 135]]}\n",
       {"parameters[0].key", "a key of the scenario schema", "trajectory.aproach_mm"}},
      {"a camera key without an index",
       kHead + "parameters:\n  - {key: cameras.fovy_deg, values: [20]}\n",
       {"parameters[0].key", "cameras.count", ""}},
      {"camera count out of range",
       kHead + "parameters:\n  - {key: cameras.count, values: [2, 1]}\n",
       {"parameters[0].values[1]", "[2, 16]", ""}},
      {"camera distance negative",
       kHead + "parameters:\n  - {key: cameras.distance_mm, values: [-5]}\n",
       {"parameters[0].values[0]", "mm", ""}},
      {"parameter given twice",
       kHead +
           "parameters:\n  - {key: method, values: [paper]}\n  - {key: method, values: [refine]}\n",
       {"parameters[1].key", "no other parameter", ""}},
      {"a parameter inside another",
       kHead + "parameters:\n  - {key: trajectory.approach_mm, values: [[510, -240, 135]]}\n"
               "  - {key: 'trajectory.approach_mm[2]', values: [140]}\n",
       {"parameters[1].key", "inside another", ""}},
      {"no parameters", kHead + "parameters: []\n", {"parameters", "at least one parameter", ""}},
      {"missing scenario key",
       "parameters:\n  - {key: method, values: [paper]}\n",
       {"scenario", "missing", ""}},
  };
  for (const auto& c : cases) expect_refused(c);
}

TEST(SweepSpecCli, RefusesAMissingSpecOrBaseScenario) {
  const ScratchDir dir("sweep_spec");
  auto r =
      run_cli("sweep '" + (dir / "none.yaml").string() + "' -o '" + (dir / "out").string() + "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("none.yaml"), std::string::npos) << r.err;
  const fs::path spec = dir.write(
      "study.yaml", "scenario: missing.yaml\nparameters:\n  - {key: method, values: [paper]}\n");
  r = run_cli("sweep '" + spec.string() + "' -o '" + (dir / "out").string() + "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("missing.yaml"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "out"));
}

TEST(SweepSpecCli, RefusesABadShard) {
  const ScratchDir dir("sweep_spec");
  const fs::path spec =
      dir.write("study.yaml", kHead + "parameters:\n  - {key: method, values: [paper]}\n");
  const auto r =
      run_cli("sweep '" + spec.string() + "' -o '" + (dir / "out").string() + "' --shard 2/2");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--shard"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "out"));
}

}  // namespace
}  // namespace sm7::app
