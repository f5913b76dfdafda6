// An output folder that can never be written is refused before any work, with exit status 2 and a
// message naming it: a file, a path under a file, the root folder, the home folder itself, a path
// that cannot be resolved.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <utility>

#include "support_cli.hpp"

namespace sm7::app {
namespace {

using namespace testing;  // run_cli, ScratchDir, kPaperScene
namespace fs = std::filesystem;

// Every command that writes a folder, with the rest of its arguments.
const char* const kCommands[] = {"run SCENE",    "paper --scenario SCENE",
                                 "render SCENE", "export-scene SCENE",
                                 "bench",        "dataset SPEC"};

std::string command_line(std::string command, const std::string& out) {
  const std::string spec = std::string(SM7_SOURCE_DIR) + "/scenes/datasets/occlusion.yaml";
  if (const auto at = command.find("SCENE"); at != std::string::npos)
    command.replace(at, 5, "'" + kPaperScene + "'");
  if (const auto at = command.find("SPEC"); at != std::string::npos)
    command.replace(at, 4, "'" + spec + "'");
  return command + " -o '" + out + "'";
}

void expect_refused(const std::string& out, const std::string& why, const std::string& env = "") {
  for (const char* command : kCommands) {
    SCOPED_TRACE(command);
    const auto r = run_cli(command_line(command, out), env);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find(out + ": -o:"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(why), std::string::npos) << r.err;
    EXPECT_TRUE(r.out.empty()) << "no work before the check: " << r.out;
  }
}

TEST(OutputDirCli, AFileIsRefused) {
  const ScratchDir dir("out-file");
  const fs::path file = dir.write("taken.txt", "mine");
  expect_refused(file.string(), "it is a file");
  EXPECT_EQ(read_text(file), "mine");
}

TEST(OutputDirCli, APathUnderAFileIsRefused) {
  const ScratchDir dir("out-under-file");
  const fs::path file = dir.write("taken.txt", "mine");
  expect_refused((file / "sub").string(), file.string() + " is a file");
}

TEST(OutputDirCli, TheRootFolderIsRefused) {
  expect_refused("/", "not the root folder itself");
}

// A path that cannot be resolved is refused for its own reason (strerror's), not as the root folder
// (one command: the check is the one every command makes).
TEST(OutputDirCli, AnUnresolvablePathIsRefusedForItsReason) {
  const ScratchDir dir("out-unresolvable");
  fs::create_symlink(dir.path() / "b", dir.path() / "a");
  fs::create_symlink(dir.path() / "a", dir.path() / "b");
  for (const auto& [out, why] :
       {std::pair{dir.path() / std::string(300, 'n') / "out",  // NAME_MAX is 255 on Linux
                  "cannot be resolved (File name too long)"},
        std::pair{dir.path() / "a" / "out",
                  "cannot be resolved (Too many levels of symbolic links)"}}) {
    const auto r = run_cli(command_line("run SCENE", out.string()));
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find(out.string() + ": -o: " + why), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("root folder"), std::string::npos) << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
  }
}

TEST(OutputDirCli, TheHomeFolderItselfIsRefused) {
  const ScratchDir dir("out-home");
  expect_refused(dir.path().string(), "not the home folder itself",
                 "HOME='" + dir.path().string() + "'");
  EXPECT_TRUE(fs::is_empty(dir.path())) << "nothing written into it";
}

// A folder replaced as a whole never takes the command's own input with it, --force or not: the
// scenario inside the folder (`run DIR/s.yaml -o DIR --force`), the folder above it (`-o DIR/..`),
// and the folder the command runs in (`-o .`, which left the caller in a deleted folder).
TEST(OutputDirCli, NeverReplacesItsInputOrTheWorkingFolder) {
  const ScratchDir dir("out-input");
  const fs::path scenario = dir / "cell" / "s.yaml";
  fs::create_directories(scenario.parent_path());
  fs::copy_file(kPaperScene, scenario);
  const std::string s = "'" + scenario.string() + "'";
  for (const std::string out : {(dir / "cell").string(), (dir / "cell" / "..").string()}) {
    for (const std::string command :
         {"run " + s, "paper --scenario " + s, "render " + s, "compare --methods paper " + s}) {
      SCOPED_TRACE(command + " -o " + out);
      const auto r = run_cli(command + " -o '" + out + "' --force");
      EXPECT_EQ(r.exit_code, 2) << r.err;
      EXPECT_NE(r.err.find(out + ": -o: the folder holds " + scenario.string() +
                           ", which this command reads"),
                std::string::npos)
          << r.err;
    }
  }
  EXPECT_TRUE(fs::is_regular_file(scenario));
  // From inside the folder: `-o .` and `-o ..` are refused, a new name inside it is taken.
  const std::string in_cell = "cd '" + (dir / "cell").string() + "' &&";
  for (const std::string out : {".", ".."}) {
    const auto r = run_cli("run '" + kPaperScene + "' -o " + out + " --force", in_cell);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find(out + ": -o: the folder"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("working folder sm7sim runs in"), std::string::npos) << r.err;
  }
  EXPECT_TRUE(fs::is_regular_file(scenario));
}

}  // namespace
}  // namespace sm7::app
