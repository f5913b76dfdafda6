// --full-frames (every look's whole image exposed, no frame kept between trials) gives the same files
// as the default (kept frames, and only the pixels a predicted search reads exposed, exactly the
// whole frame's there): `run` on the paper's scene and on a scene with obstacles (a step hidden from
// one camera, the last steps in region B, so the track is lost and found again), and `compare` with
// a method that adds refinement looks; `run` of the lens scene (a pinhole camera beside remapped
// ones), of a scene whose cameras move (a bump and jitter: a jittered camera's frames never recur),
// and `run --frames` (a frame sink gets every look's whole image, so the frames and videos are the
// same files too). Every file of each
// output folder is compared byte for byte (compare's timing.json and provenance.json, wall times
// and what made the folder, aside).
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
    if (name == "timing.json" || name == "provenance.json") continue;  // wall times
    EXPECT_EQ(read_text(a / name), read_text(b / name)) << name;
  }
}

void expect_both_ways_equal_in(const ScratchDir& dir, const std::string& command) {
  int exit_code[2] = {-1, -1};
  for (const char* way : {"", " --full-frames"}) {
    const auto r = run_cli(command + way + " --figures none -o '" +
                           (dir / (*way ? "full" : "default")).string() + "'");
    // 1: a trial the run reports as failed (a moving camera's robot may not settle); both ways alike.
    ASSERT_LE(r.exit_code, 1) << command << way << ": " << r.err;
    exit_code[*way ? 1 : 0] = r.exit_code;
  }
  EXPECT_EQ(exit_code[0], exit_code[1]);
  expect_same_files(dir / "default", dir / "full");
}

void expect_both_ways_equal(const std::string& command, const std::string& tag) {
  const ScratchDir dir(tag);
  expect_both_ways_equal_in(dir, command);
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

TEST(FullFramesCli, RunOfTheLensSceneGivesTheSameFiles) {
  expect_both_ways_equal("run '" + std::string(SM7_SOURCE_DIR) + "/scenes/examples/lens.yaml'",
                         "ff-lens");
}

TEST(FullFramesCli, RunWithAMovingCameraGivesTheSameFiles) {
  const ScratchDir dir("ff-moving");
  std::string yaml = read_text(kObstacleScene);
  const std::string side = "resolution_px: [640, 480],";  // the last camera's, the side camera
  const auto at = yaml.rfind(side);
  ASSERT_NE(at, std::string::npos);
  yaml.replace(at, side.size(),
               "resolution_px: [640, 480], jitter: {translate_mm: 0.3, rotate_deg: 0.03}, bump: "
               "{at_step: 10, translate_mm: [10, 0, 0], rotate_deg: [0, 1, 0]},");
  const fs::path file = dir.write("moving.yaml", yaml);
  expect_both_ways_equal_in(dir, "run '" + file.string() + "' --trials 2");
}

TEST(FullFramesCli, RunWithFramesGivesTheSameFramesAndVideos) {
  const ScratchDir dir("ff-frames");
  expect_both_ways_equal_in(dir, "run '" + kObstacleScene + "' --trials 2 --frames");
  EXPECT_TRUE(fs::exists(dir / "default/frames/front/step_10.png"));
  EXPECT_TRUE(fs::exists(dir / "default/frames/side.avi"));
}

}  // namespace
}  // namespace sm7::app
