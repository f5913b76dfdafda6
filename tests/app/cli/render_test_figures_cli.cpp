// The figures of `run` (tracks.png) drawn from their data once the results are in place: in the
// formats --figures asks for, old drawings of new data removed; bad --figures refused before any
// work; and on a machine without matplotlib the same results and data, exit status 0, and one note
// on stderr saying how to get the figures.
#include <gtest/gtest.h>

#include <filesystem>

#include "support_cli.hpp"

namespace sm7::app {
namespace {

using namespace testing;  // run_cli, ScratchDir, ScopedEnv, read_text, count_of, kPaperScene
namespace fs = std::filesystem;

std::string run_args(const fs::path& out, const std::string& more = "") {
  return "run '" + kPaperScene + "' -o '" + out.string() + "' " + more;
}

TEST(FiguresCli, RunDrawsTheFormatsAskedForFromTheDataBesideThem) {
  const ScratchDir dir("figures-run");
  const auto r = run_cli(run_args(dir / "out", "--figures svg,pdf"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::is_regular_file(dir / "out/tracks_data.csv"));
  EXPECT_TRUE(fs::is_regular_file(dir / "out/tracks.svg"));
  EXPECT_TRUE(fs::is_regular_file(dir / "out/tracks.pdf"));
  EXPECT_FALSE(fs::exists(dir / "out/tracks.png"));
  EXPECT_EQ(r.err.find("figures skipped"), std::string::npos) << r.err;
  // Again with none: the drawings of the earlier data are gone, the data and results are there.
  const std::string result = read_text(dir / "out/result.json");
  ASSERT_EQ(run_cli(run_args(dir / "out", "--figures none")).exit_code, 0);
  EXPECT_FALSE(fs::exists(dir / "out/tracks.svg"));
  EXPECT_FALSE(fs::exists(dir / "out/tracks.pdf"));
  EXPECT_TRUE(fs::is_regular_file(dir / "out/tracks_data.csv"));
  EXPECT_EQ(read_text(dir / "out/result.json"), result);
}

TEST(FiguresCli, BadFiguresIsRefusedBeforeAnyWork) {
  const ScratchDir dir("figures-bad");
  for (const std::string& command :
       {run_args(dir / "run", "--figures gif"),
        "paper -o '" + (dir / "paper").string() + "' --figures png,tiff"}) {
    const auto r = run_cli(command);
    EXPECT_EQ(r.exit_code, 2) << command;
    EXPECT_NE(r.err.find("--figures: expected png, svg and/or pdf"), std::string::npos) << r.err;
  }
  EXPECT_FALSE(fs::exists(dir / "run"));
  EXPECT_FALSE(fs::exists(dir / "paper"));
}

TEST(FiguresCli, WithoutMatplotlibTheResultsAndDataAreWrittenAndOneNoteSaysSo) {
  const ScratchDir dir("figures-no-mpl");
  ASSERT_EQ(run_cli(run_args(dir / "with")).exit_code, 0);
  ASSERT_TRUE(fs::is_regular_file(dir / "with/tracks.png"));
  CliResult r;
  {
    const ScopedEnv env("SM7_PYTHON", python_without_matplotlib(dir).c_str());
    r = run_cli(run_args(dir / "without"));
  }
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(count_of(r.err, "figures skipped"), 1) << r.err;
  EXPECT_EQ(count_of(r.err, "apt-get install python3-matplotlib"), 1) << r.err;
  EXPECT_NE(r.err.find("then sm7sim plot " + (dir / "without").string()), std::string::npos)
      << r.err;
  for (const char* f : {"result.json", "steps.csv", "tracks_data.csv"})
    EXPECT_EQ(read_text(dir / "without" / f), read_text(dir / "with" / f)) << f;
  EXPECT_FALSE(fs::exists(dir / "without/tracks.png"));
  // And the figure comes later, the same as if it had been drawn then.
  ASSERT_EQ(run_cli("plot '" + (dir / "without").string() + "'").exit_code, 0);
  EXPECT_TRUE(read_text(dir / "without/tracks.png") == read_text(dir / "with/tracks.png"));
}

}  // namespace
}  // namespace sm7::app
