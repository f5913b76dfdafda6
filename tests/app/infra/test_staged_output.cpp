// app/infra/staged_output: a folder is committed as a whole. A child process commits a new output
// over an old one and is stopped (_exit, as by kill -9: no destructor runs) at each point of the
// commit; the folder then holds the old output or the new one entirely, never a mix, and the next
// command into it leaves nothing of the killed one. Also the one rule of output folders (own
// output, another command's, unrelated files, --force).
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <map>
#include <ostream>
#include <string>

#include "app/infra/errors.hpp"
#include "app/infra/staged_output.hpp"
#include "support_cli.hpp"

namespace sm7::app {
namespace {

using namespace testing;  // ScratchDir, read_text
namespace fs = std::filesystem;
using Listing = std::map<std::string, std::string>;  // relative path -> contents

Listing listing(const fs::path& dir) {
  Listing files;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (e.is_regular_file()) files[fs::relative(e.path(), dir).string()] = read_text(e.path());
  }
  return files;
}

void write_output(const fs::path& dir, const std::string& version) {
  StagedOutput out(dir, "test-command");
  out.write_text("result.json", version + " result\n");
  out.write_text("sub/steps.csv", version + " steps\n");
  out.write_text(version + "_only.txt", version + "\n");
  out.commit();
}

// What is beside `dir` in its parent besides dir itself.
std::vector<std::string> leftovers(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir.parent_path()))
    if (e.path() != dir) names.push_back(e.path().filename().string());
  return names;
}

CommitPoint g_stop_at;
void stop_here(CommitPoint point) {
  if (point == g_stop_at) ::_exit(0);
}

struct KillCase {
  CommitPoint point;
  bool no_exchange;
  const char* expect;  // "old", "new" or "none" (the folder absent until the next command)
};

std::string case_name(const KillCase& c) {
  const char* const names[] = {"Staged", "OldMovedAside", "Swapped", "OldHalfRemoved"};
  return std::string(names[static_cast<int>(c.point)]) +
         (c.no_exchange ? "_TwoRenames" : "_Exchange");
}
// What ctest's test list shows of a case (gtest prints a type it does not know as its bytes).
void PrintTo(const KillCase& c, std::ostream* os) {
  *os << case_name(c);
}

class CommitKill : public ::testing::TestWithParam<KillCase> {};

TEST_P(CommitKill, LeavesTheOldOrTheNewOutputWholeAndTheNextCommandCleansUp) {
  const KillCase c = GetParam();
  const ScratchDir scratch("staged-kill");
  const fs::path dir = scratch / "out";
  write_output(dir, "old");
  const Listing old_files = listing(dir);
  write_output(scratch / "reference", "new");
  const Listing new_files = listing(scratch / "reference");
  fs::remove_all(scratch / "reference");
  ASSERT_NE(old_files, new_files);
  ASSERT_EQ(old_files.count(kOutputMarker), 1u);

  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    g_stop_at = c.point;
    commit_test_hooks().at = stop_here;
    commit_test_hooks().no_exchange = c.no_exchange;
    write_output(dir, "new");
    ::_exit(3);  // the point was never reached
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status));
  ASSERT_EQ(WEXITSTATUS(status), 0) << "the commit never reached the point";

  const std::string expect = c.expect;
  if (expect == "none") {
    EXPECT_FALSE(fs::exists(dir)) << "between the two renames";
  } else {
    EXPECT_EQ(listing(dir), expect == "old" ? old_files : new_files);
  }
  EXPECT_FALSE(leftovers(dir).empty()) << "the killed commit left its staging or old folder";

  // The next command into the folder: before any work it restores or keeps a whole output and
  // removes what the killed one left.
  claim_output_dir(dir, "test-command", false, {});
  EXPECT_TRUE(leftovers(dir).empty());
  EXPECT_EQ(listing(dir), expect == "new" ? new_files : old_files);
  write_output(dir, "third");
  EXPECT_TRUE(leftovers(dir).empty());
  EXPECT_EQ(read_text(dir / "result.json"), "third result\n");
  EXPECT_FALSE(fs::exists(dir / "old_only.txt"));
  EXPECT_FALSE(fs::exists(dir / "new_only.txt"));
}

INSTANTIATE_TEST_SUITE_P(Points, CommitKill,
                         ::testing::Values(KillCase{CommitPoint::kStaged, false, "old"},
                                           KillCase{CommitPoint::kSwapped, false, "new"},
                                           KillCase{CommitPoint::kOldHalfRemoved, false, "new"},
                                           KillCase{CommitPoint::kStaged, true, "old"},
                                           KillCase{CommitPoint::kOldMovedAside, true, "none"},
                                           KillCase{CommitPoint::kSwapped, true, "new"},
                                           KillCase{CommitPoint::kOldHalfRemoved, true, "new"}),
                         [](const ::testing::TestParamInfo<KillCase>& p) {
                           return case_name(p.param);
                         });

TEST(StagedOutput, AReRunReplacesTheFolderAsAWhole) {
  const ScratchDir scratch("staged-rerun");
  const fs::path dir = scratch / "out";
  write_output(dir, "old");
  write_output(dir, "new");
  EXPECT_FALSE(fs::exists(dir / "old_only.txt"));
  EXPECT_EQ(read_text(dir / "result.json"), "new result\n");
  EXPECT_TRUE(leftovers(dir).empty());
}

TEST(StagedOutput, AFailedRunLeavesNeitherAFolderNorItsStaging) {
  const ScratchDir scratch("staged-failed");
  const fs::path dir = scratch / "out";
  {
    StagedOutput out(dir, "test-command");
    out.write_text("result.json", "never committed\n");
  }
  EXPECT_FALSE(fs::exists(dir));
  EXPECT_TRUE(fs::is_empty(scratch.path()));
}

TEST(OutputFolderRule, OwnOutputIsTakenOthersOnlyWithForce) {
  const ScratchDir scratch("staged-rule");
  const fs::path own = scratch / "own";
  write_output(own, "old");
  EXPECT_NO_THROW(claim_output_dir(own, "test-command", false, {}));
  EXPECT_NO_THROW(claim_output_dir(scratch / "missing", "test-command", false, {}));
  fs::create_directories(scratch / "empty");
  EXPECT_NO_THROW(claim_output_dir(scratch / "empty", "test-command", false, {}));

  const auto refused = [](const fs::path& dir, const std::string& command, const std::string& why) {
    try {
      claim_output_dir(dir, command, false, {});
      ADD_FAILURE() << dir << " taken by " << command;
    } catch (const UserError& e) {
      EXPECT_NE(std::string(e.what()).find(dir.string() + ": -o:"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(why), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("--force"), std::string::npos) << e.what();
    }
  };
  refused(own, "another-command", "the output of sm7sim test-command");
  scratch.write("users/notes.txt", "the user's own file");
  refused(scratch / "users", "test-command", "files sm7sim test-command did not write");
  scratch.write("broken/.sm7-output.json", "{not json");
  refused(scratch / "broken", "test-command", "did not write");

  EXPECT_NO_THROW(claim_output_dir(own, "another-command", true, {}));
  EXPECT_NO_THROW(claim_output_dir(scratch / "users", "test-command", true, {}));
  EXPECT_EQ(read_text(scratch / "users/notes.txt"), "the user's own file") << "claiming is no work";
  EXPECT_THROW(claim_output_dir("/", "test-command", true, {}), UserError);
}

// Replacing a folder as a whole never takes with it what the command reads, or the folder the
// command runs in, with --force or without: `dataset-eval DS -o DS --force` deleted the dataset, a
// folder holding the scenario went with it, `-o .` left the caller's shell in a deleted folder.
TEST(OutputFolderRule, NeverReplacesWhatItReadsOrTheWorkingFolder) {
  const ScratchDir scratch("staged-reads");
  const fs::path own = scratch / "own";
  write_output(own, "old");
  const fs::path scenario = scratch.write("own/s.yaml", "seed: 1\n");
  const auto refused = [](const fs::path& dir, const std::vector<fs::path>& reads,
                          const std::string& why) {
    for (const bool force : {false, true}) {
      try {
        claim_output_dir(dir, "test-command", force, reads);
        ADD_FAILURE() << dir << " taken, force " << force;
      } catch (const UserError& e) {
        EXPECT_NE(std::string(e.what()).find(dir.string() + ": -o:"), std::string::npos)
            << e.what();
        EXPECT_NE(std::string(e.what()).find(why), std::string::npos) << e.what();
      }
    }
  };
  refused(own, {scenario}, "the folder holds " + scenario.string() + ", which this command reads");
  refused(own, {own}, "the folder is " + own.string());
  refused(own / "..", {scenario}, "which this command reads");  // a folder above the input
  fs::create_directory_symlink(own, scratch / "alias");         // the same folder by another name
  refused(scratch / "alias", {scenario}, "which this command reads");
  EXPECT_EQ(read_text(scenario), "seed: 1\n");
  // What the command does not read, beside the folder, does not matter.
  EXPECT_NO_THROW(claim_output_dir(own, "test-command", false, {scratch / "elsewhere.yaml"}));
  EXPECT_NO_THROW(claim_output_dir(scratch / "own2", "test-command", false, {scenario}));

  // The working folder, and a folder above it.
  const fs::path before = fs::current_path();
  fs::create_directories(own / "inner");
  fs::current_path(own / "inner");
  const auto here = [&](const fs::path& dir, const std::string& why) {
    try {
      claim_output_dir(dir, "test-command", true, {});
      ADD_FAILURE() << dir << " taken";
    } catch (const UserError& e) {
      EXPECT_NE(std::string(e.what()).find(why), std::string::npos) << e.what();
    }
  };
  here(".", "the folder is the working folder sm7sim runs in");
  here("..", "the folder holds the working folder sm7sim runs in");
  EXPECT_NO_THROW(claim_output_dir("new", "test-command", false, {}));  // a new name inside it
  fs::current_path(before);
  EXPECT_TRUE(fs::is_directory(own / "inner"));
}

}  // namespace
}  // namespace sm7::app
