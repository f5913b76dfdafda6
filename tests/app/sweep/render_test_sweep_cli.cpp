// `sm7sim sweep` end to end on a small scene (two cameras, five steps): a point gives the numbers
// `run` gives for the same scenario written by hand; a point the scenario loader refuses is recorded
// with its message; shards merged are the unsharded folder byte for byte; a run killed with SIGKILL
// and run again is the folder of a clean run; another spec in the folder is refused.
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "support_cli.hpp"
#include "support_csv.hpp"

namespace sm7::app {
namespace {

using namespace testing;  // run_cli, ScratchDir, read_text
namespace fs = std::filesystem;
using Json = nlohmann::json;

// The small scene, with the approach point's height as a placeholder.
std::string scene(const std::string& approach_z) {
  return R"(name: small
seed: 4242
cameras:
  - {name: front, position_mm: [2650, -50, 800], look_at_mm: [450, -50, 200], fovy_deg: 18, resolution_px: [640, 480]}
  - {name: side, position_mm: [2300, 900, 700], look_at_mm: [450, -50, 200], fovy_deg: 18, resolution_px: [640, 480]}
target:
  position_mm: [512.949, -243.686, 132.3]
trajectory:
  steps: 5
  start: {theta1_deg: 40, theta2_deg: -95, d3_mm: 40, theta4_deg: 55}
  approach_mm: [512.949, -243.686, )" +
         approach_z + R"(]
)";
}

// Every file below dir (relative path -> bytes) but provenance.json (what made the folder and when:
// it differs from run to run, and its own tests are in tests/app/cli/render_test_provenance_cli.cpp).
std::map<std::string, std::string> files_of(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    const std::string name = fs::relative(e.path(), dir).string();
    if (e.is_regular_file() && name != "provenance.json") files[name] = read_text(e.path());
  }
  return files;
}

void expect_same_folders(const fs::path& a, const fs::path& b) {
  const auto fa = files_of(a), fb = files_of(b);
  std::vector<std::string> na, nb;
  for (const auto& [k, v] : fa) na.push_back(k);
  for (const auto& [k, v] : fb) nb.push_back(k);
  ASSERT_EQ(na, nb);
  for (const auto& [k, v] : fa) EXPECT_TRUE(v == fb.at(k)) << k << " differs";
}

// Writes the small scene and a study of it (`study` follows its scenario line) into dir, and runs
// the study into dir/out without figures.
CliResult sweep_small(const ScratchDir& dir, const std::string& study) {
  dir.write("small.yaml", scene("142.3"));
  const fs::path spec = dir.write("study.yaml", "scenario: small.yaml\n" + study);
  return run_cli("sweep '" + spec.string() + "' -o '" + (dir / "out").string() +
                 "' --figures none");
}

TEST(SweepCli, APointIsRunOfTheSameScenarioAndAnInvalidPointIsRecorded) {
  const ScratchDir dir("sweep");
  auto r = sweep_small(dir, R"(trials: 2
parameters:
  - {key: 'trajectory.approach_mm[2]', values: [150, 5000]}
)");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // The same scenario as a file, edited by hand.
  const fs::path by_hand = dir.write("point0.yaml", scene("150"));
  r = run_cli("run '" + by_hand.string() + "' --trials 2 --figures none -o '" +
              (dir / "run").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Json run = Json::parse(read_text(dir / "run/result.json"));
  const Json point = Json::parse(read_text(dir / "out/points/000000.json"));
  ASSERT_EQ(point["status"], "run");
  ASSERT_EQ(point["trials"].size(), 2u);
  for (int t = 0; t < 2; ++t) EXPECT_EQ(point["trials"][t], run["trials"][t]) << "trial " << t;
  EXPECT_EQ(point["parameters"]["trajectory.approach_mm[2]"], 150);
  // The summary's statistics are those of run's summary.
  const Json summary = Json::parse(read_text(dir / "out/summary.json"));
  EXPECT_EQ(summary["points"][0]["placement_error_rms_mm"],
            run["summary"]["placement_error_rms_mm"]);
  EXPECT_EQ(summary["points"][0]["fit_rms_px"], run["summary"]["fit_rms_px"]);

  // 5 m above the target is out of the SM7's reach: the loader's message, recorded.
  const Json bad = Json::parse(read_text(dir / "out/points/000001.json"));
  EXPECT_EQ(bad["status"], "invalid");
  EXPECT_NE(bad["message"].get<std::string>().find("trajectory.approach_mm"), std::string::npos)
      << bad["message"];
  EXPECT_TRUE(bad["trials"].empty());
  EXPECT_EQ(summary["points"][1]["status"], "invalid");

  // sweep.csv: a row per trial of the valid point, one for the invalid point; per-axis errors.
  std::istringstream csv(read_text(dir / "out/sweep.csv"));
  std::string header, line;
  std::getline(csv, header);
  EXPECT_EQ(header.rfind("point,trajectory.approach_mm[2],method,trial,seed,status,error_x_mm", 0),
            0u)
      << header;
  std::vector<std::string> rows;
  while (std::getline(csv, line)) rows.push_back(line);
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[0].rfind("0,150,paper,0,", 0), 0u) << rows[0];
  EXPECT_EQ(rows[2].rfind("1,5000,,,,invalid,", 0), 0u) << rows[2];
  const Json& t0 = run["trials"][0];
  const double ex = t0["final_position_mm"][0].get<double>() - t0["target_mm"][0].get<double>();
  std::stringstream fields(rows[0]);
  std::vector<std::string> f;
  for (std::string x; std::getline(fields, x, ',');) f.push_back(x);
  ASSERT_GE(f.size(), 12u);
  EXPECT_DOUBLE_EQ(std::stod(f[6]), ex);
  EXPECT_DOUBLE_EQ(std::stod(f[9]), t0["placement_error_rms_mm"].get<double>());
}

TEST(SweepCli, AVariedMethodIsTheMethodColumnOnce) {
  const ScratchDir dir("sweep_method");
  const auto r = sweep_small(dir, R"(trials: 1
parameters:
  - {key: method, values: [paper, refine, no_such_method]}
)");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* file : {"sweep.csv", "summary.csv"}) {
    SCOPED_TRACE(file);
    // read_csv refuses a header with a column name twice.
    std::vector<CsvRow> rows;
    ASSERT_NO_THROW(rows = read_csv(dir / "out" / file));
    // Each point's method, the refused one's (no scenario) from its varied value.
    std::vector<std::string> methods;
    for (const CsvRow& row : rows) methods.push_back(row.at("method"));
    EXPECT_EQ(methods, (std::vector<std::string>{"paper", "refine", "no_such_method"}));
  }
}

const char* kShardSpec = R"(scenario: small.yaml
trials: 1
parameters:
  - {key: cameras.count, values: [2, 3]}
  - {key: 'trajectory.approach_mm[2]', values: [142.3, 9999]}
)";

TEST(SweepCli, ShardsMergedAreTheUnshardedFolder) {
  const ScratchDir dir("sweep");
  dir.write("small.yaml", scene("142.3"));
  const fs::path spec = dir.write("study.yaml", kShardSpec);
  const std::string s = "sweep '" + spec.string() + "' --figures none ";
  ASSERT_EQ(run_cli(s + "-o '" + (dir / "whole").string() + "'").exit_code, 0);
  ASSERT_EQ(run_cli(s + "--shard 0/2 -o '" + (dir / "s0").string() + "'").exit_code, 0);
  ASSERT_EQ(run_cli(s + "--shard 1/2 --jobs 2 -o '" + (dir / "s1").string() + "'").exit_code, 0);
  // One shard alone is not the whole.
  auto r = run_cli("sweep-merge '" + (dir / "s0").string() + "' --figures none -o '" +
                   (dir / "m").string() + "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("missing"), std::string::npos) << r.err;
  r = run_cli("sweep-merge '" + (dir / "s1").string() + "' '" + (dir / "s0").string() +
              "' --figures none -o '" + (dir / "m").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  expect_same_folders(dir / "whole", dir / "m");
  // The arranged cameras ran: 2 and 3 cameras in the trials of the valid points.
  const Json p0 = Json::parse(read_text(dir / "whole/points/000000.json"));
  const Json p2 = Json::parse(read_text(dir / "whole/points/000002.json"));
  EXPECT_EQ(p0["trials"][0]["cameras"].size(), 2u);
  EXPECT_EQ(p2["trials"][0]["cameras"].size(), 3u);
  EXPECT_EQ(p0["trials"][0]["cameras"][0]["name"], "cam_0");
  EXPECT_EQ(Json::parse(read_text(dir / "whole/points/000001.json"))["status"], "invalid");
}

TEST(SweepCli, AKilledRunResumesToTheFolderOfACleanRun) {
  const ScratchDir dir("sweep");
  dir.write("small.yaml", scene("142.3"));
  const fs::path spec = dir.write("study.yaml", R"(scenario: small.yaml
trials: 1
parameters:
  - {key: 'trajectory.approach_mm[2]', values: [142.3, 145, 150, 155]}
)");
  const std::string s = "sweep '" + spec.string() + "' --figures none -o ";
  ASSERT_EQ(run_cli(s + "'" + (dir / "clean").string() + "'").exit_code, 0);
  // Killed (SIGKILL: nothing can tidy up) once the first point is stored.
  const fs::path out = dir / "killed";
  const auto r = run_program(
      "/bin/sh", "-c \"'" + std::string(SM7_CLI) + "' " + s + "'" + out.string() +
                     "' >/dev/null 2>&1 & pid=\\$!; i=0; while [ ! -e '" +
                     (out / "points/000000.json").string() +
                     "' ] && [ \\$i -lt 6000 ]; do sleep 0.02; i=\\$((i+1)); done; kill -9 \\$pid; "
                     "wait \\$pid; exit 0\"");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  ASSERT_TRUE(fs::exists(out / "points/000000.json"));
  ASSERT_FALSE(fs::exists(out / "summary.csv")) << "the run ended before the kill";
  const auto again = run_cli(s + "'" + out.string() + "'");
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_NE(again.out.find("already complete"), std::string::npos);
  EXPECT_EQ(again.out.find(" 0 already complete"), std::string::npos) << again.out;
  expect_same_folders(dir / "clean", out);

  // Another spec in the same folder is refused, the folder untouched.
  const fs::path other = dir.write("other.yaml", R"(scenario: small.yaml
trials: 1
parameters:
  - {key: 'trajectory.approach_mm[2]', values: [142.3]}
)");
  const auto refused =
      run_cli("sweep '" + other.string() + "' --figures none -o '" + out.string() + "'");
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_NE(refused.err.find("another spec"), std::string::npos) << refused.err;
  expect_same_folders(dir / "clean", out);
}

}  // namespace
}  // namespace sm7::app

namespace sm7::app {
namespace {

using namespace testing;  // run_cli, ScratchDir, read_text
namespace fs = std::filesystem;

// `sweep --frames`: the chosen points only, the images `run --frames` draws for the same scenario,
// the results byte for byte those without it; resumed, sharded and merged; bad lists refused.
TEST(SweepCli, FramesOfTheChosenPointsOnlyWithTheResultsUnchanged) {
  const ScratchDir dir("sweep_frames");
  dir.write("small.yaml", scene("142.3"));
  const fs::path spec = dir.write("study.yaml", R"(scenario: small.yaml
trials: 1
parameters:
  - {key: 'trajectory.approach_mm[2]', values: [142.3, 150]}
)");
  const std::string s = "sweep '" + spec.string() + "' --figures none ";
  ASSERT_EQ(run_cli(s + "-o '" + (dir / "plain").string() + "'").exit_code, 0);
  auto r = run_cli(s + "--frames 1 -o '" + (dir / "framed").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto plain = files_of(dir / "plain");
  const auto framed = files_of(dir / "framed");
  // Every file of the plain folder is in the framed one, the same; the framed one adds point 1's
  // frames and nothing else.
  for (const auto& [name, bytes] : plain) {
    ASSERT_TRUE(framed.count(name)) << name;
    EXPECT_TRUE(framed.at(name) == bytes) << name << " differs with --frames";
  }
  int added = 0;
  for (const auto& [name, bytes] : framed) {
    if (plain.count(name)) continue;
    ++added;
    EXPECT_EQ(name.rfind("points/000001/", 0), 0u) << name;
  }
  EXPECT_FALSE(fs::exists(dir / "framed/points/000000"));
  // The point's frames are those `run --frames` draws for the same scenario, image for image.
  const fs::path by_hand = dir.write("point1.yaml", scene("150"));
  r = run_cli("run '" + by_hand.string() + "' --frames --figures none -o '" +
              (dir / "run").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  int images = 0;
  for (const auto& [name, bytes] : files_of(dir / "run")) {
    if (name.rfind("frames/", 0) != 0) continue;
    const std::string in_point = "points/000001/" + name;
    ASSERT_TRUE(framed.count(in_point)) << in_point;
    if (fs::path(name).extension() == ".png") {
      EXPECT_TRUE(framed.at(in_point) == bytes) << in_point;
      ++images;
    }
  }
  EXPECT_EQ(images, 2 * (5 + 1));  // two cameras, five steps and the target look
  EXPECT_GE(added, images + 2);    // and the two videos
  EXPECT_TRUE(fs::is_regular_file(dir / "framed/points/000001/frames/front.avi"));

  // Resumed with --frames 0: the folder made without frames gets point 0's, its results unchanged.
  r = run_cli(s + "--frames 0 -o '" + (dir / "plain").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(read_text(dir / "plain/sweep.csv") == plain.at("sweep.csv"));
  EXPECT_TRUE(fs::is_regular_file(dir / "plain/points/000000/frames/side/step_04.png"));
  EXPECT_FALSE(fs::exists(dir / "plain/points/000001"));
  // Shards: each draws the chosen points it owns; the merge keeps them.
  ASSERT_EQ(run_cli(s + "--shard 1/2 --frames 1 -o '" + (dir / "s1").string() + "'").exit_code, 0);
  ASSERT_EQ(run_cli(s + "--shard 0/2 -o '" + (dir / "s0").string() + "'").exit_code, 0);
  r = run_cli("sweep-merge '" + (dir / "s0").string() + "' '" + (dir / "s1").string() +
              "' --figures none -o '" + (dir / "m").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto merged = files_of(dir / "m");
  for (const auto& [name, bytes] : framed) {
    ASSERT_TRUE(merged.count(name)) << name;
    if (fs::path(name).extension() != ".avi") {
      EXPECT_TRUE(merged.at(name) == bytes) << name;
    }
  }
  EXPECT_EQ(merged.size(), framed.size());

  // Bad lists: exit 2 naming the option, nothing written.
  for (const char* bad : {"2", "x", "1,,0", "-1", "0,0"}) {
    r = run_cli(s + "--frames '" + bad + "' -o '" + (dir / "bad").string() + "'");
    EXPECT_EQ(r.exit_code, 2) << bad;
    EXPECT_NE(r.err.find("--frames"), std::string::npos) << bad << ": " << r.err;
    EXPECT_FALSE(fs::exists(dir / "bad")) << bad;
  }
}

}  // namespace
}  // namespace sm7::app
