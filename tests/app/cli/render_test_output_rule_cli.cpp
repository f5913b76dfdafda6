// The one rule of output folders, through the real CLI: a command replaces its own earlier output as
// a whole (render leaves no camera image of the earlier render), refuses another command's output
// or files it did not write before any work unless --force, and --force replaces the folder whole.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "support_cli.hpp"

namespace sm7::app {
namespace {

using namespace testing;  // run_cli, ScratchDir, read_text, kPaperScene
namespace fs = std::filesystem;

const std::string kMinimal = std::string(SM7_SOURCE_DIR) + "/scenes/examples/minimal.yaml";

std::set<std::string> files_in(const fs::path& dir) {
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.insert(e.path().filename().string());
  return names;
}

std::string marker_command(const fs::path& dir) {
  return nlohmann::json::parse(read_text(dir / ".sm7-output.json")).at("command");
}

// Every command that writes a folder, with the rest of its arguments (refused before any work).
std::string command_line(const std::string& command, const fs::path& out) {
  const std::string scene = "'" + kPaperScene + "'";
  const std::string spec = "'" + std::string(SM7_SOURCE_DIR) + "/scenes/datasets/occlusion.yaml'";
  const std::string tail = " -o '" + out.string() + "'";
  if (command == "run" || command == "render" || command == "export-scene")
    return command + " " + scene + tail;
  if (command == "paper") return "paper --scenario " + scene + tail;
  if (command == "dataset") return "dataset " + spec + tail;
  return command + tail;  // bench
}
const char* const kCommands[] = {"run", "paper", "render", "export-scene", "bench", "dataset"};

TEST(OutputRuleCli, RenderReplacesAnEarlierRenderWhole) {
  const ScratchDir dir("rule-render");
  const fs::path out = dir / "out";
  ASSERT_EQ(run_cli("render '" + kPaperScene + "' -o '" + out.string() + "'").exit_code, 0);
  EXPECT_EQ(files_in(out),
            (std::set<std::string>{".sm7-output.json", "cam_centre.png", "cam_left.png",
                                   "cam_right.png", "frame.json", "provenance.json"}));
  const auto r = run_cli("render '" + kMinimal + "' -o '" + out.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // Only the images frame.json names: minimal.yaml's two cameras.
  const nlohmann::json frame = nlohmann::json::parse(read_text(out / "frame.json"));
  std::set<std::string> expected{".sm7-output.json", "frame.json", "provenance.json"};
  for (const auto& c : frame["cameras"]) expected.insert(c["image"].get<std::string>());
  EXPECT_EQ(expected.size(), 5u);
  EXPECT_EQ(files_in(out), expected);
  EXPECT_EQ(marker_command(out), "render");
}

TEST(OutputRuleCli, RunReplacesItsOwnEarlierOutputWhole) {
  const ScratchDir dir("rule-run");
  const fs::path out = dir / "out";
  const std::string run = "run '" + kMinimal + "' --figures none -o '" + out.string() + "'";
  ASSERT_EQ(run_cli(run).exit_code, 0);
  EXPECT_EQ(marker_command(out), "run");
  const std::string first = read_text(out / "result.json");
  dir.write("out/added_later.txt", "not part of the run");
  const auto r = run_cli(run);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_FALSE(fs::exists(out / "added_later.txt"));
  EXPECT_EQ(read_text(out / "result.json"), first) << "the same seed";
}

TEST(OutputRuleCli, EveryCommandRefusesUnrelatedFilesOrAnotherCommandsOutput) {
  const ScratchDir dir("rule-refuse");
  const fs::path users = dir / "users";
  dir.write("users/notes.txt", "the user's own file");
  const fs::path scene = dir / "scene";
  ASSERT_EQ(run_cli("export-scene '" + kPaperScene + "' -o '" + scene.string() + "'").exit_code,
            0);
  const std::set<std::string> scene_files = files_in(scene);
  for (const char* command : kCommands) {
    SCOPED_TRACE(command);
    for (const fs::path& out : {users, scene}) {
      if (out == scene && std::string(command) == "export-scene") continue;  // its own
      const auto r = run_cli(command_line(command, out));
      EXPECT_EQ(r.exit_code, 2) << r.err;
      EXPECT_NE(r.err.find(out.string()), std::string::npos) << r.err;
      EXPECT_NE(r.err.find("--force"), std::string::npos) << r.err;
      EXPECT_TRUE(r.out.empty()) << "no work before the check: " << r.out;
    }
    EXPECT_EQ(read_text(users / "notes.txt"), "the user's own file");
    EXPECT_EQ(files_in(scene), scene_files);
  }
  const auto r = run_cli(command_line("render", scene));
  EXPECT_NE(r.err.find("the output of sm7sim export-scene"), std::string::npos) << r.err;
}

TEST(OutputRuleCli, ForceReplacesTheFolderWhole) {
  const ScratchDir dir("rule-force");
  const fs::path users = dir / "users";
  dir.write("users/notes.txt", "the user's own file");
  const auto r =
      run_cli("export-scene '" + kPaperScene + "' --force -o '" + users.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_FALSE(fs::exists(users / "notes.txt"));
  EXPECT_TRUE(fs::is_regular_file(users / "scene.xml"));
  EXPECT_EQ(marker_command(users), "export-scene");
}

}  // namespace
}  // namespace sm7::app
