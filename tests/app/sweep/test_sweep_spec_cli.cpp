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
  std::vector<Refusal> cases = {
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
      {"one key in two spellings",
       kHead + "parameters:\n  - {key: 'trajectory.approach_mm[2]', values: [140]}\n"
               "  - {key: 'trajectory.approach_mm[02]', values: [150]}\n",
       {":4:", "parameters[1].key", "trajectory.approach_mm[02] is trajectory.approach_mm[2]"}},
      {"a range whose draws overflow",
       kHead + "parameters:\n  - {key: 'trajectory.approach_mm[2]', range: [-1e308, 1e308]}\n"
               "random_points: 2\n",
       {"parameters[0].range", "a finite number", "overflows"}},
      {"an empty set",
       kHead + "set: {}\nparameters:\n  - {key: method, values: [paper]}\n",
       {":2: set:", "at least one key path", "got an empty map"}},
      {"a malformed set path",
       kHead + "set: {'trajectory..approach_mm': [510, -240, 135]}\n"
               "parameters:\n  - {key: method, values: [paper]}\n",
       {"set.trajectory..approach_mm", "a scenario key path",
        "got the path 'trajectory..approach_mm'"}},
      {"the camera list set beside the arrangement",
       kHead +
           "set: {cameras: [{name: a, position_mm: [2000, 0, 800], look_at_mm: [450, -50, 200], "
           "fovy_deg: 20}]}\nparameters:\n  - {key: cameras.count, values: [2, 4]}\n",
       {"set.cameras", "camera arrangement of parameters[0] (cameras.count)", ""}},
      {"a camera set whole beside the arrangement",
       kHead +
           "set: {'cameras[0]': {name: a, position_mm: [2000, 0, 800], look_at_mm: [450, -50, "
           "200], fovy_deg: 20}}\nparameters:\n  - {key: cameras.distance_mm, values: [2000]}\n",
       {"set.cameras[0]", "(cameras.distance_mm)", ""}},
      {"the base scenario's file not found",
       "scenario: paper/none.yaml\nparameters:\n  - {key: method, values: [paper]}\n",
       {":1: scenario:", "got no such file (looked for /", "/paper/none.yaml)"}},
  };
  // A parameter of several keys named as a column of sweep.csv or summary.csv would lose that
  // column or give the file two of one name.
  for (const char* name : {"method", "status", "point", "seed", "trial", "message"}) {
    cases.push_back({std::string("a parameter named ") + name,
                     kHead + "parameters:\n  - {name: " + name +
                         ", keys: ['cameras[0].distortion.k1', 'cameras[1].distortion.k1'], "
                         "values: [0]}\n",
                     {":3:", "parameters[0].name", std::string("got '") + name + "'"}});
  }
  // The scenario's own `seed` as a parameter's key is a column's name too.
  cases.push_back({"a parameter of the key seed",
                   kHead + "parameters:\n  - {key: seed, values: [1, 2]}\n",
                   {"parameters[0].key", "not a column", "got 'seed'"}});
  // The arrangement gives each camera a fovy_deg: a base camera with intrinsics is refused once,
  // naming the parameter, not every point made invalid.
  cases.push_back(
      {"the arrangement on a camera with intrinsics",
       "scenario: " + std::string(SM7_SOURCE_DIR) +
           "/scenes/examples/lens.yaml\nparameters:\n  - {key: cameras.count, values: [2, 3]}\n",
       {":3: parameters[0].key: cameras.count", "intrinsics", ""}});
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

TEST(SweepSpecCli, RefusesBadTrials) {
  const ScratchDir dir("sweep_spec");
  const fs::path spec =
      dir.write("study.yaml", kHead + "parameters:\n  - {key: method, values: [paper]}\n");
  for (const char* bad : {"0", "10001", "-3"}) {
    const auto r = run_cli("sweep '" + spec.string() + "' -o '" + (dir / "out").string() +
                           "' --trials " + bad + " --figures none");
    EXPECT_EQ(r.exit_code, 2) << bad << "\n" << r.err;
    EXPECT_NE(r.err.find("--trials"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir / "out"));
  }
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
