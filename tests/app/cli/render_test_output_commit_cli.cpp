// How run and render commit their output: a write that fails (a full disk) names the file the user
// asked for, never a staging copy, and leaves no folder the run created; what a killed commit left
// (staging folders, an old output moved aside) is removed by the next command into the folder.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "support_cli.hpp"

namespace sm7::app {
namespace {

using namespace testing;  // run_cli, ScratchDir, read_text, kPaperScene
namespace fs = std::filesystem;

TEST(OutputCommitCli, AFullDiskNamesTheUsersFileAndLeavesNoFolder) {
  const ScratchDir dir("commit-full");
  const fs::path out = dir / "out";
  // Files limited to 4 KiB (result.json and steps.csv are larger): the write fails as on a full
  // disk (EFBIG, with SIGXFSZ ignored so that the write returns the error).
  const std::string command = "bash -c \"trap '' XFSZ; ulimit -f 4; '" SM7_CLI "' run '" +
                              kPaperScene + "' --trials 1 -o '" + out.string() + "'\" >'" +
                              (dir / "log").string() + "' 2>&1";
  const int status = std::system(command.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 2);
  const std::string log = read_text(dir / "log");
  EXPECT_NE(log.find((out / "result.json").string() + ": cannot be written"), std::string::npos)
      << log;
  EXPECT_EQ(log.find(".sm7-staging"), std::string::npos) << "a staging name leaked: " << log;
  EXPECT_FALSE(fs::exists(out)) << "the run created the folder and wrote nothing into it";
}

TEST(OutputCommitCli, WhatAKilledCommitLeftIsRemovedByTheNextCommand) {
  const ScratchDir dir("commit-stale");
  const fs::path out = dir / "out";
  ASSERT_EQ(run_cli("render '" + kPaperScene + "' --step 1 -o '" + out.string() + "'").exit_code, 0);
  // PIDs above the kernel's limit (pid_max is at most 2^22) belong to no process: a staging
  // folder beside the output, an old output moved aside, and a staging folder inside the output
  // (where earlier versions staged).
  dir.write(".out.sm7-staging-9999999/frame.json", "left by a killed render");
  dir.write(".out.sm7-old-9999998/frame.json", "the output before a killed commit");
  dir.write("out/.sm7-staging-9999997/frame.json", "left by an earlier version");
  const auto r = run_cli("render '" + kPaperScene + "' --step 2 -o '" + out.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir.path())) names.push_back(e.path().filename());
  EXPECT_EQ(names, std::vector<std::string>{"out"});
  EXPECT_FALSE(fs::exists(out / ".sm7-staging-9999997"));
  EXPECT_NE(read_text(out / "frame.json").find("\"step\": 2"), std::string::npos);
}

}  // namespace
}  // namespace sm7::app
