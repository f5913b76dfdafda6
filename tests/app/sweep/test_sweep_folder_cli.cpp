// A sweep's folder without trials to run (every point invalid: the approach out of the SM7's reach),
// so it takes no rendering: the same files wherever the command runs from and however the spec's
// path is spelled; --trials recorded, and a folder resumed only with its own count; the results
// table on stdout, a line per point.
#include <gtest/gtest.h>

#include <filesystem>

#include "support_cli.hpp"

namespace sm7::app {
namespace {

using namespace testing;  // run_cli, run_program, ScratchDir, read_text, count_of
namespace fs = std::filesystem;

// Two points, both refused by the scenario loader (5 m and 6 m above the target are out of reach).
const std::string kSpec =
    "scenario: ../paper/no_obstacle.yaml\n"
    "parameters:\n"
    "  - {key: 'trajectory.approach_mm[2]', values: [5000, 6000]}\n";

// The folder's files by their path inside it, with their bytes.
std::map<std::string, std::string> files_of(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) files[fs::relative(e.path(), dir).string()] = read_text(e.path());
  return files;
}

TEST(SweepFolderCli, FilesDoNotDependOnTheWorkingFolderOrTheSpellingOfThePath) {
  const ScratchDir dir("sweep_folder");
  fs::create_directories(dir / "studies");
  fs::create_directories(dir / "paper");
  fs::copy_file(std::string(SM7_SOURCE_DIR) + "/scenes/paper/no_obstacle.yaml",
                dir / "paper/no_obstacle.yaml");
  const fs::path spec = dir.write("studies/s.yaml", kSpec);
  // From the spec's own folder, by its name; and from elsewhere by a longer path to the same file.
  const auto here = run_program("/bin/sh", "-c \"cd '" + (dir / "studies").string() + "' && '" +
                                               SM7_CLI + "' sweep s.yaml -o ../a --figures none\"");
  ASSERT_EQ(here.exit_code, 0) << here.err;
  const auto there = run_cli("sweep '" + (dir / "paper/../studies/./s.yaml").string() + "' -o '" +
                             (dir / "b").string() + "' --figures none");
  ASSERT_EQ(there.exit_code, 0) << there.err;
  // Every file but provenance.json, which records the command line as given.
  auto a = files_of(dir / "a"), b = files_of(dir / "b");
  ASSERT_EQ(a.erase("provenance.json"), 1u);
  ASSERT_EQ(b.erase("provenance.json"), 1u);
  ASSERT_GE(a.size(), 5u);  // sweep.json, 2 points, sweep.csv, summary.csv, summary.json, marker
  for (const auto& [name, bytes] : a) {
    ASSERT_TRUE(b.count(name)) << name;
    EXPECT_EQ(bytes, b.at(name)) << name;
  }
  EXPECT_EQ(a.size(), b.size());
  // The loader's message names the base by its file's name, and where in it.
  const std::string point = a.at("points/000000.json");
  EXPECT_NE(point.find("no_obstacle.yaml:"), std::string::npos) << point;
  EXPECT_EQ(point.find(dir.path().string()), std::string::npos) << point;
  EXPECT_EQ(point.find("../paper"), std::string::npos) << point;
}

TEST(SweepFolderCli, TrialsOptionIsRecordedAndAResumeKeepsItsCount) {
  const ScratchDir dir("sweep_folder");
  const fs::path spec = dir.write(
      "s.yaml", "scenario: " + kPaperScene + "\ntrials: 2\n" + kSpec.substr(kSpec.find("param")));
  const std::string out = (dir / "out").string();
  const auto first =
      run_cli("sweep '" + spec.string() + "' -o '" + out + "' --trials 3 --figures none");
  ASSERT_EQ(first.exit_code, 0) << first.err;
  EXPECT_NE(read_text(dir / "out/sweep.json").find("\"trials\": 3"), std::string::npos);
  EXPECT_NE(first.out.find("2 points (2 invalid) x 3 trials"), std::string::npos) << first.out;
  // The spec's 2 trials into the folder of 3: refused, naming both counts; the folder kept.
  const auto before = files_of(dir / "out");
  const auto again = run_cli("sweep '" + spec.string() + "' -o '" + out + "' --figures none");
  EXPECT_EQ(again.exit_code, 2) << again.err;
  EXPECT_NE(again.err.find("made with 3 trials per point, this run asks for 2"), std::string::npos)
      << again.err;
  EXPECT_EQ(files_of(dir / "out"), before);
  // The same count resumes.
  const auto resumed =
      run_cli("sweep '" + spec.string() + "' -o '" + out + "' --trials 3 --figures none");
  EXPECT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_NE(resumed.out.find("2 already complete"), std::string::npos) << resumed.out;
}

TEST(SweepFolderCli, PrintsTheResultsTableAsPaperDoes) {
  const ScratchDir dir("sweep_folder");
  const fs::path spec =
      dir.write("s.yaml", "scenario: " + kPaperScene + "\n" + kSpec.substr(kSpec.find("param")));
  const auto r =
      run_cli("sweep '" + spec.string() + "' -o '" + (dir / "out").string() + "' --figures none");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // The header as paper's (app/report/paper_report.cpp), then a line per point with its value.
  EXPECT_NE(r.out.find("placed | placement error (9), mm:  mean    std    min    max | fit error "
                       "(8), px: max\n"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("\n0     5000                      (invalid)   0/0  |"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("\n1     6000 "), std::string::npos) << r.out;
  EXPECT_EQ(count_of(r.out, "(invalid)"), 2) << r.out;
}

// A key whose path is a column's name (`seed`) is varied under a name of its own; without one it is
// refused, naming it.
TEST(SweepFolderCli, AKeyNamedAsAColumnIsVariedUnderItsOwnName) {
  const ScratchDir dir("sweep_folder");
  const std::string base = "scenario: " + kPaperScene + "\n" + kSpec.substr(kSpec.find("param"));
  const fs::path named =
      dir.write("named.yaml", base + "  - {key: seed, name: scenario_seed, values: [1, 2]}\n");
  const auto r =
      run_cli("sweep '" + named.string() + "' -o '" + (dir / "out").string() + "' --figures none");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string csv = read_text(dir / "out/sweep.csv");
  const std::string header = csv.substr(0, csv.find('\n'));
  EXPECT_EQ(header.find("point,trajectory.approach_mm[2],scenario_seed,method,trial,seed,"), 0u)
      << header;
  EXPECT_EQ(count_of(header, ",seed,"), 1) << header;
  EXPECT_EQ(count_of(csv, "\n"), 5) << csv;  // the header, then 2 x 2 invalid points
  const fs::path bare = dir.write("bare.yaml", base + "  - {key: seed, values: [1, 2]}\n");
  const auto refused =
      run_cli("sweep '" + bare.string() + "' -o '" + (dir / "bare").string() + "' --figures none");
  EXPECT_EQ(refused.exit_code, 2) << refused.err;
  EXPECT_NE(refused.err.find("parameters[1].key"), std::string::npos) << refused.err;
  EXPECT_NE(refused.err.find("got 'seed'"), std::string::npos) << refused.err;
  const fs::path method =
      dir.write("method.yaml", base + "  - {key: method, name: m, values: [paper]}\n");
  const auto no_name =
      run_cli("sweep '" + method.string() + "' -o '" + (dir / "m").string() + "' --figures none");
  EXPECT_EQ(no_name.exit_code, 2) << no_name.err;
  EXPECT_NE(no_name.err.find("parameters[1].name"), std::string::npos) << no_name.err;
  EXPECT_FALSE(fs::exists(dir / "bare"));
  EXPECT_FALSE(fs::exists(dir / "m"));
}

}  // namespace
}  // namespace sm7::app
