// SIGTERM or SIGINT sent to the parent alone (as Slurm and CI runners do) while `run --jobs 2`
// works: the parent forwards it to its workers, waits for them, exits 128 + the signal, and leaves
// no output and no process behind. The same while the figure scripts draw: they are stopped before
// the parent exits, and no figure is left half drawn.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>
#include <vector>

#include "support_cli.hpp"

namespace sm7::app {
namespace {

using namespace testing;  // ScratchDir, read_text, kPaperScene
namespace fs = std::filesystem;

std::vector<pid_t> children_of(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/task/" + std::to_string(pid) + "/children");
  std::vector<pid_t> pids;
  for (pid_t p; in >> p;) pids.push_back(p);
  return pids;
}

bool alive(pid_t pid) {
  return ::kill(pid, 0) == 0;
}

void expect_clean_stop(int signal_number) {
  SCOPED_TRACE(signal_number == SIGTERM ? "SIGTERM" : "SIGINT");
  const ScratchDir dir("interrupt");
  const fs::path out = dir / "out";
  const fs::path log = dir / "stderr.txt";
  const pid_t parent = ::fork();
  ASSERT_GE(parent, 0);
  if (parent == 0) {
    std::freopen("/dev/null", "w", stdout);
    std::freopen(log.c_str(), "w", stderr);
    ::execl(SM7_CLI, SM7_CLI, "run", kPaperScene.c_str(), "--trials", "8", "--jobs", "2", "-o",
            out.c_str(), nullptr);
    ::_exit(127);
  }
  // Wait until both workers run, then signal the parent only.
  std::vector<pid_t> workers;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while ((workers = children_of(parent)).size() < 2 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  ASSERT_EQ(workers.size(), 2u) << "the run did not start its two workers";
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  ASSERT_EQ(::kill(parent, signal_number), 0);
  int status = 0;
  ASSERT_EQ(::waitpid(parent, &status, 0), parent);
  ASSERT_TRUE(WIFEXITED(status)) << "the parent must stop by itself, not be killed";
  EXPECT_EQ(WEXITSTATUS(status), 128 + signal_number);
  // The parent reaped its workers before it exited: they are gone, not orphaned or zombies.
  for (pid_t w : workers) EXPECT_FALSE(alive(w)) << "worker " << w << " outlived the parent";
  EXPECT_FALSE(fs::exists(out)) << "no output from an interrupted run";
  EXPECT_NE(read_text(log).find("interrupted by signal"), std::string::npos) << read_text(log);
}

TEST(InterruptCli, SigtermStopsTheWorkersAndWritesNothing) {
  expect_clean_stop(SIGTERM);
}

TEST(InterruptCli, SigintStopsTheWorkersAndWritesNothing) {
  expect_clean_stop(SIGINT);
}

// A stand-in for the figures' Python (SM7_PYTHON): it records its pid, starts a figure beside each
// data file it is given, and would write late.txt into the output folder a minute later.
std::string slow_figure_python(const fs::path& dir) {
  return "#!/bin/sh\n"
         "for f in \"$@\"; do case \"$f\" in *_data.csv) printf half > \"${f%_data.csv}.png\";; "
         "esac; done\n"
         "echo $$ > '" + (dir / "figure.pid").string() + "'\n"
         "i=0; while [ $i -lt 600 ]; do sleep 0.1; i=$((i + 1)); done\n"
         "for f in \"$@\"; do case \"$f\" in *_data.csv) echo late > \"${f%/*}/late.txt\";; "
         "esac; done\n";
}

TEST(InterruptCli, SigtermWhileTheFiguresAreDrawnStopsTheirScriptAndLeavesNoHalfFigure) {
  const ScratchDir dir("interrupt-figures");
  const fs::path out = dir / "out";
  const fs::path log = dir / "stderr.txt";
  const fs::path python = dir.write("python", slow_figure_python(dir.path()));
  fs::permissions(python, fs::perms::owner_all);
  const pid_t parent = ::fork();
  ASSERT_GE(parent, 0);
  if (parent == 0) {
    std::freopen("/dev/null", "w", stdout);
    std::freopen(log.c_str(), "w", stderr);
    ::setenv("SM7_PYTHON", python.c_str(), 1);
    ::execl(SM7_CLI, SM7_CLI, "run", kPaperScene.c_str(), "--trials", "1", "-o", out.c_str(),
            nullptr);
    ::_exit(127);
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (!fs::exists(dir / "figure.pid") && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ASSERT_TRUE(fs::exists(dir / "figure.pid")) << "the figures were never started: " << read_text(log);
  std::this_thread::sleep_for(std::chrono::milliseconds(100));  // the pid written, the shell waiting
  const pid_t script = std::stoi(read_text(dir / "figure.pid"));
  ASSERT_EQ(::kill(parent, SIGTERM), 0);
  int status = 0;
  ASSERT_EQ(::waitpid(parent, &status, 0), parent);
  ASSERT_TRUE(WIFEXITED(status)) << "the parent must stop by itself, not be killed";
  EXPECT_EQ(WEXITSTATUS(status), 128 + SIGTERM);
  EXPECT_FALSE(alive(script)) << "the figure script outlived sm7sim";
  // The results were complete before the figures; no half-drawn figure and nothing late remains.
  EXPECT_TRUE(fs::exists(out / "result.json"));
  for (const auto& e : fs::directory_iterator(out))
    EXPECT_NE(e.path().extension(), ".png") << e.path() << " left half drawn";
  EXPECT_FALSE(fs::exists(out / "late.txt"));
  EXPECT_NE(read_text(log).find("figures not drawn (interrupted)"), std::string::npos)
      << read_text(log);
}

}  // namespace
}  // namespace sm7::app
