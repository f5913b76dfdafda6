// `sm7sim plot DIR` on small fixed figure data (tests/figures/data): it draws every figure under the
// folder in the formats asked for, refuses bad input with exit status 2 writing nothing, says what
// to install without matplotlib (exit 1), and finds the figure scripts from the program's own place:
// beside it in ../share/sm7sim/python, else the source tree's, unless SM7_PYTHON_DIR says otherwise.
#include <gtest/gtest.h>

#include <filesystem>
#include <set>

#include "support_cli.hpp"

namespace sm7::app {
namespace {

using namespace testing;  // run_cli, run_program, ScratchDir, ScopedEnv, read_text, count_of
namespace fs = std::filesystem;

const fs::path kData = fs::path(SM7_SOURCE_DIR) / "tests/figures/data";

// Shell-quoted.
std::string q(const fs::path& p) {
  std::string s(1, '\'');
  s.append(p.string()).push_back('\'');
  return s;
}

// A folder like paper's: Figs 8-9 at the top, a condition's tracks below, and a dataset's summary.
fs::path figure_folder(const ScratchDir& dir) {
  const fs::path root = dir / "results";
  fs::create_directories(root / "A_type_5");
  fs::create_directories(root / "dataset");
  fs::copy_file(kData / "fig8_region_A_data.csv", root / "fig8_region_A_data.csv");
  fs::copy_file(kData / "fig9_region_B_data.csv", root / "fig9_region_B_data.csv");
  fs::copy_file(kData / "tracks_data.csv", root / "A_type_5/tracks_data.csv");
  fs::copy_file(kData / "summary_data.csv", root / "dataset/summary_data.csv");
  return root;
}

std::set<std::string> files_under(const fs::path& dir) {
  std::set<std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) files.insert(fs::relative(e.path(), dir).string());
  return files;
}

TEST(PlotCli, DrawsEveryFigureUnderTheFolderInEachFormat) {
  const ScratchDir dir("plot");
  const fs::path root = figure_folder(dir);
  const auto r = run_cli("plot " + q(root) + " --figures svg,png,pdf");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("4 figures (png,svg,pdf) drawn"), std::string::npos) << r.out;
  for (const char* stem : {"fig8_region_A", "fig9_region_B", "A_type_5/tracks", "dataset/summary"})
    for (const char* format : {".png", ".svg", ".pdf"})
      EXPECT_GT(fs::file_size(root / (std::string(stem) + format)), 1000u) << stem << format;
  // And provenance.json, plot's record of the redrawing; nothing else (no temporary files).
  EXPECT_EQ(files_under(root).size(), 4u + 12u + 1u);
  EXPECT_NE(read_text(root / "provenance.json").find("\"command\": \"plot\""), std::string::npos);
  // The same bytes again.
  const std::string svg = read_text(root / "A_type_5/tracks.svg");
  ASSERT_EQ(run_cli("plot " + q(root / "A_type_5") + " --figures svg").exit_code, 0);
  EXPECT_TRUE(read_text(root / "A_type_5/tracks.svg") == svg);
}

TEST(PlotCli, BadInputExits2NamingTheFolderAndWritesNothing) {
  const ScratchDir dir("plot-bad");
  fs::create_directories(dir / "empty");
  dir.write("other/notes.csv", "a,b\n1,2\n");
  const fs::path root = figure_folder(dir);
  const auto before = files_under(dir.path());
  const struct {
    std::string args, message;
  } cases[] = {
      {"plot " + q(dir / "missing"), "missing: no such folder"},
      {"plot " + q(dir / "empty"), "empty: holds no figure data (expected one of tracks_data.csv"},
      {"plot " + q(dir / "other"), "other: holds no figure data"},
      {"plot " + q(root) + " --figures none", "--figures none draws nothing"},
      {"plot " + q(root) + " --figures gif", "--figures: expected png, svg and/or pdf"},
  };
  for (const auto& c : cases) {
    const auto r = run_cli(c.args);
    EXPECT_EQ(r.exit_code, 2) << c.args;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << c.args << ": " << r.err;
  }
  // A data file that is not as sm7sim writes it: the scripts name it, nothing is drawn.
  dir.write("results/fig9_region_B_data.csv", "condition,bar\nA,simulated\n");
  const auto r = run_cli("plot " + q(root));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("fig9_region_B_data.csv: the header lacks the column"), std::string::npos)
      << r.err;
  EXPECT_EQ(files_under(dir.path()), before);
}

TEST(PlotCli, WithoutMatplotlibExits1SayingWhatToInstall) {
  const ScratchDir dir("plot-no-mpl");
  const fs::path root = figure_folder(dir);
  for (const std::string& python :
       {python_without_matplotlib(dir).string(), std::string("/no/python")}) {
    const ScopedEnv env("SM7_PYTHON", python.c_str());
    const auto r = run_cli("plot " + q(root));
    EXPECT_EQ(r.exit_code, 1) << r.err;
    EXPECT_EQ(count_of(r.err, "apt-get install python3-matplotlib"), 1) << r.err;
    EXPECT_NE(r.err.find("tried " + python), std::string::npos) << r.err;
    EXPECT_EQ(files_under(root).size(), 4u);
  }
}

// The scripts beside a moved program (its installed layout) win over the source tree's; without
// them the program still finds the source tree's; SM7_PYTHON_DIR overrides both.
TEST(PlotCli, FindsTheScriptsFromTheProgramsOwnPlace) {
  const ScratchDir dir("plot-moved");
  const fs::path root = figure_folder(dir);
  const fs::path program = dir / "prefix/bin/sm7sim";
  fs::create_directories(program.parent_path());
  fs::copy_file(SM7_CLI, program);
  fs::permissions(program, fs::perms::owner_all, fs::perm_options::add);
  // Stand-in scripts that say where they were found.
  const auto fake_scripts = [&](const fs::path& folder, const std::string& mark) {
    dir.write(fs::relative(folder / "sm7_figures/__init__.py", dir.path()).string(), "");
    dir.write(fs::relative(folder / "sm7_figures/__main__.py", dir.path()).string(),
              "import sys\nfor a in sys.argv[1:]:\n    if a.endswith('_data.csv'):\n"
              "        open(a[:-len('_data.csv')] + '.png', 'w').write('" +
                  mark + "')\n");
  };
  fake_scripts(dir / "prefix/share/sm7sim/python", "installed");
  fake_scripts(dir / "elsewhere", "elsewhere");

  ASSERT_EQ(run_program(program, "plot " + q(root)).exit_code, 0);
  EXPECT_EQ(read_text(root / "fig8_region_A.png"), "installed");
  {
    const ScopedEnv env("SM7_PYTHON_DIR", (dir / "elsewhere").c_str());
    ASSERT_EQ(run_program(program, "plot " + q(root)).exit_code, 0);
    EXPECT_EQ(read_text(root / "fig8_region_A.png"), "elsewhere");
  }
  fs::remove_all(dir / "prefix/share");
  {
    // Without a share folder beside it, the program's data folder (and so the scripts' python/)
    // is the one SM7_DATA_DIR names: here the source tree, with the real scripts.
    const ScopedEnv data("SM7_DATA_DIR", SM7_SOURCE_DIR);
    const auto r = run_program(program, "plot " + q(root / "A_type_5"));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(read_text(root / "A_type_5/tracks.png").substr(1, 3), "PNG");  // the real scripts'
  }
  {
    const ScopedEnv env("SM7_PYTHON_DIR", (dir / "nowhere").c_str());
    const auto none = run_program(program, "plot " + q(root));
    EXPECT_EQ(none.exit_code, 1);
    EXPECT_NE(none.err.find("are in none of " + (dir / "nowhere").string()), std::string::npos)
        << none.err;
  }
}

}  // namespace
}  // namespace sm7::app
