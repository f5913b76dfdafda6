// Dataset specs: the examples in scenes/datasets/ load, and every kind of bad input (a malformed
// spec, an impossible draw, zero samples, a bad --shard, a folder that holds something else) gets
// one clear message naming the key, exit status 2, and nothing written. Nothing here renders: each
// case fails before the first sample is made.
#include <gtest/gtest.h>

#include <filesystem>
#include <ostream>

#include "app/scenario/dataset_spec.hpp"
#include "support_bad_input.hpp"
#include "support_cli.hpp"

namespace sm7::app {
namespace {

using testing::run_cli;
using testing::ScratchDir;
namespace fs = std::filesystem;

std::string valid_spec() {
  return std::string("name: t\nseed: 3\nsamples: 4\nscene: ") + SM7_SOURCE_DIR +
         "/scenes/paper/no_obstacle.yaml\n"
         "poses: {mode: joint_limits, theta1_deg: [-20, 60], theta2_deg: [-120, 0], d3_mm: [0, "
         "150]}\n"
         "obstacles: {count: [0, 1], size_mm: [40, 80], distance_mm: [200, 400], occluded_share: "
         "0.5}\n";
}

std::string replace(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "test bug: '" << from << "' not in the spec";
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

TEST(DatasetSpec, ExamplesLoad) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(fs::path(SM7_SOURCE_DIR) / "scenes" / "datasets")) {
    if (e.path().extension() != ".yaml") continue;
    SCOPED_TRACE(e.path().string());
    const DatasetSpec spec = load_dataset_spec(e.path().string());
    EXPECT_GT(spec.samples, 0);
    EXPECT_FALSE(dataset_spec_identity_text(spec).empty());
    ++n;
  }
  EXPECT_GE(n, 1);
}

TEST(DatasetSpec, IdentityFollowsTheTextButNotTheCount) {
  const ScratchDir dir("spec-id");
  const auto a = load_dataset_spec(dir.write("a.yaml", valid_spec()).string());
  const auto b = load_dataset_spec(dir.write("b.yaml", valid_spec()).string());
  const auto c =
      load_dataset_spec(dir.write("c.yaml", replace(valid_spec(), "seed: 3", "seed: 4")).string());
  // More samples, and a comment: the same samples, so the same identity.
  const auto more = load_dataset_spec(
      dir.write("more.yaml", "# grown\n" + replace(valid_spec(), "samples: 4", "samples: 40"))
          .string());
  ASSERT_NE(a.samples, more.samples);
  EXPECT_EQ(dataset_spec_identity_text(a), dataset_spec_identity_text(b));
  EXPECT_NE(dataset_spec_identity_text(a), dataset_spec_identity_text(c));
  EXPECT_EQ(dataset_spec_identity_text(a), dataset_spec_identity_text(more));
}

struct Case {
  const char* what;
  std::string yaml;
  const char* fragment;  // must appear in the message
};
// What ctest's test list shows of a case (gtest prints a type it does not know as its bytes).
void PrintTo(const Case& c, std::ostream* os) { *os << c.what; }

class DatasetSpecErrors : public ::testing::TestWithParam<Case> {};

TEST_P(DatasetSpecErrors, RejectedWithAClearMessage) {
  const Case& c = GetParam();
  const ScratchDir dir("spec-err");
  const fs::path file = dir.write("bad.yaml", c.yaml);
  const fs::path out = dir / "out";
  const auto r = run_cli("dataset '" + file.string() + "' -o '" + out.string() + "'");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find(c.fragment), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out)) << "nothing may be written";
}

INSTANTIATE_TEST_SUITE_P(
    All, DatasetSpecErrors,
    ::testing::Values(
        Case{"malformed YAML", "samples: [1, 2\n", "bad.yaml"},
        Case{"unknown key", valid_spec() + "colour: red\n",
             "colour: expected one of the known keys"},
        Case{"zero samples", replace(valid_spec(), "samples: 4", "samples: 0"),
             "samples: expected a number of samples"},
        // 2^32 + 1 narrowed to int before the range check was 1 sample.
        Case{"samples that overflow an int",
             replace(valid_spec(), "samples: 4", "samples: 4294967297"),
             "samples: expected a number of samples in [1, 1000000]"},
        Case{"samples twice", replace(valid_spec(), "samples: 4", "samples: 2\nsamples: 5"),
             "samples: expected each key once"},
        Case{"missing samples", replace(valid_spec(), "samples: 4\n", ""), "samples: missing"},
        Case{"second YAML document", valid_spec() + "---\nsamples: 9\n",
             "expected one YAML document"},
        Case{"list as a key", valid_spec() + "? [a, b]\n: 1\n", "a plain name as the key"},
        Case{"missing scene file",
             replace(valid_spec(), "scenes/paper/no_obstacle.yaml", "nowhere.yaml"),
             "scene: expected a scenario file"},
        Case{"joint range outside the limits",
             replace(valid_spec(), "theta1_deg: [-20, 60]", "theta1_deg: [-20, 160]"),
             "poses.theta1_deg[1]: expected a number in [-110, 110]"},
        Case{"reversed range", replace(valid_spec(), "d3_mm: [0, 150]", "d3_mm: [150, 0]"),
             "poses.d3_mm: expected [lo, hi] with lo <= hi"},
        Case{"unknown pose mode", replace(valid_spec(), "mode: joint_limits", "mode: anywhere"),
             "poses.mode: expected joint_limits or trajectory"},
        Case{"unknown shape",
             replace(valid_spec(), "count: [0, 1]", "count: [0, 1], shapes: [cone]"),
             "obstacles.shapes[0]: expected box, sphere or cylinder"},
        Case{"obstacle that can never be placed",
             replace(valid_spec(), "distance_mm: [200, 400]", "distance_mm: [20, 60]"),
             "obstacles.distance_mm: an obstacle can never be placed"},
        Case{"occlusion without obstacles", replace(valid_spec(), "count: [0, 1]", "count: 0"),
             "obstacles.count: expected at least one obstacle"},
        Case{"share out of range",
             replace(valid_spec(), "occluded_share: 0.5", "occluded_share: 1.5"),
             "obstacles.occluded_share: expected a number in [0, 1]"},
        Case{"unknown appearance key", valid_spec() + "appearance: {floor_texture: [noise]}\n",
             "appearance.floor_texture: expected one of the known keys"},
        Case{"unknown texture", valid_spec() + "appearance: {floor_textures: [marble]}\n",
             "appearance.floor_textures[0]: expected checker, stripes, gradient or noise"},
        Case{"texture twice",
             valid_spec() + "appearance: {background_textures: [noise, noise]}\n",
             "appearance.background_textures[1]: expected each texture once"},
        Case{"no textures", valid_spec() + "appearance: {floor_textures: []}\n",
             "appearance.floor_textures: expected a list of at least one"},
        Case{"tag side out of range", valid_spec() + "appearance: {tag_side_mm: [20, 90]}\n",
             "appearance.tag_side_mm[0]: expected a number in [30, 150]"},
        Case{"key light below the horizon",
             valid_spec() + "appearance: {key_light: {elevation_deg: [-10, 40]}}\n",
             "appearance.key_light.elevation_deg[0]: expected a number in [5, 90]"},
        Case{"unknown key light key", valid_spec() + "appearance: {key_light: {colour: 1}}\n",
             "appearance.key_light.colour: expected one of the known keys"},
        Case{"unknown color", valid_spec() + "appearance: {color: blue}\n",
             "appearance.color: expected grey or rgb"},
        Case{"no pose sees the tag",
             replace(valid_spec(), "theta1_deg: [-20, 60], theta2_deg: [-120, 0]",
                     "theta1_deg: [100, 110], theta2_deg: [0, 5]"),
             "poses: sample 0: no pose in 1000 draws"}),
    [](const ::testing::TestParamInfo<Case>& param) {
      return testing::param_name(param.param.what);
    });

TEST(DatasetCli, BadShardIsRejected) {
  const ScratchDir dir("shard");
  const fs::path file = dir.write("s.yaml", valid_spec());
  for (const char* shard : {"3/3", "1", "a/b", "0/0", "-1/2"}) {
    SCOPED_TRACE(shard);
    const auto r = run_cli("dataset '" + file.string() + "' -o '" + (dir / "out").string() +
                           "' --shard " + shard);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find("--shard"), std::string::npos) << r.err;
  }
  EXPECT_FALSE(fs::exists(dir / "out"));
}

TEST(DatasetCli, RefusesAFolderThatHoldsSomethingElse) {
  const ScratchDir dir("refuse");
  const fs::path file = dir.write("s.yaml", valid_spec());
  dir.write("out/notes.txt", "mine");
  const auto r = run_cli("dataset '" + file.string() + "' -o '" + (dir / "out").string() + "'");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("not empty and is not a previous run of this spec"), std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("--force"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "out" / "samples"));
  EXPECT_EQ(testing::read_text(dir / "out" / "notes.txt"), "mine");
}

TEST(DatasetCli, MergeRefusesMissingSamplesAndOtherSpecs) {
  const ScratchDir dir("merge-err");
  const auto r = run_cli("dataset-merge '" + (dir / "nothing").string() + "' -o '" +
                         (dir / "out").string() + "'");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("not a dataset folder"), std::string::npos) << r.err;
  // A dataset folder with no samples yet: every sample is missing.
  dir.write("shard/dataset.json",
            R"({"format": "sm7sim-dataset-1", "spec_identity": "x", "samples": 3})");
  const auto m = run_cli("dataset-merge '" + (dir / "shard").string() + "' -o '" +
                         (dir / "out").string() + "'");
  EXPECT_EQ(m.exit_code, 2) << m.err;
  EXPECT_NE(m.err.find("3 of 3 samples are missing"), std::string::npos) << m.err;
  dir.write("other/dataset.json",
            R"({"format": "sm7sim-dataset-1", "spec_identity": "y", "samples": 3})");
  const auto o = run_cli("dataset-merge '" + (dir / "shard").string() + "' '" +
                         (dir / "other").string() + "' -o '" + (dir / "out").string() + "'");
  EXPECT_EQ(o.exit_code, 2) << o.err;
  EXPECT_NE(o.err.find("made from another spec"), std::string::npos) << o.err;
  EXPECT_FALSE(fs::exists(dir / "out"));
}

}  // namespace
}  // namespace sm7::app
