// --full-frames gives the same files as the region render (only the pixels a predicted search
// reads are rendered and exposed, exactly the whole frame's there): `run` on the paper's scene and
// on a scene with obstacles (a step hidden from one camera, the last steps in region B, so the
// track is lost and found again), and `compare` with a method that adds refinement looks. Every
// file of each output folder is compared byte for byte (compare's timing.json, wall times, aside).
#include <gtest/gtest.h>

#include <set>

#include "support_cli.hpp"

namespace sm7::app {
namespace {

using namespace testing;  // run_cli, ScratchDir, read_text, kPaperScene
namespace fs = std::filesystem;

std::set<std::string> files_in(const fs::path& dir) {
  std::set<std::string> names;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) names.insert(fs::relative(e.path(), dir).string());
  return names;
}

void expect_same_files(const fs::path& a, const fs::path& b) {
  const std::set<std::string> names = files_in(a);
  EXPECT_EQ(names, files_in(b));
  EXPECT_TRUE(names.count("result.json") || names.count("compare.json"));
  for (const std::string& name : names) {
    if (name == "timing.json") continue;  // wall times
    EXPECT_EQ(read_text(a / name), read_text(b / name)) << name;
  }
}

void expect_both_ways_equal(const std::string& command, const std::string& tag) {
  const ScratchDir dir(tag);
  for (const char* way : {"", " --full-frames"}) {
    const auto r = run_cli(command + way + " --figures none -o '" +
                           (dir / (*way ? "full" : "regions")).string() + "'");
    ASSERT_EQ(r.exit_code, 0) << command << way << ": " << r.err;
  }
  expect_same_files(dir / "regions", dir / "full");
}

const std::string kObstacleScene = std::string(SM7_SOURCE_DIR) + "/scenes/examples/minimal.yaml";

TEST(FullFramesCli, RunOnThePaperSceneGivesTheSameFiles) {
  expect_both_ways_equal("run '" + kPaperScene + "' --trials 2", "ff-paper");
}

TEST(FullFramesCli, RunWithObstaclesGivesTheSameFiles) {
  expect_both_ways_equal("run '" + kObstacleScene + "' --trials 2", "ff-obstacles");
}

TEST(FullFramesCli, CompareWithRefinementLooksGivesTheSameFiles) {
  expect_both_ways_equal(
      "compare '" + kObstacleScene + "' --methods paper,refine:rounds=2 --trials 1", "ff-compare");
}

}  // namespace
}  // namespace sm7::app
