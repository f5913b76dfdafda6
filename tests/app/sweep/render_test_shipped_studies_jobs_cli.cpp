// Every study spec shipped in scenes/studies/, cut to two points and one trial, writes the same
// files with `--jobs 1` (one worker: the second point runs on the first point's cell, taken over
// when its scene has the same structure) and with `--jobs 2` (each point on a cell of its own):
// every file byte for byte. One file is left out: provenance.json, which records what made the folder
// and when (its wall time); no other file holds a timing, as running the cut specs both ways showed.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <string>

#include "support_cli.hpp"

namespace sm7::app {
namespace {

using namespace testing;  // run_cli, ScratchDir, read_text
namespace fs = std::filesystem;

const fs::path kStudies = fs::path(SM7_SOURCE_DIR) / "scenes/studies";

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

// The spec with one trial, its base scenario named by its full path, and two points: the last grid
// parameter keeps its first two values, every other its first one; random parameters (a range)
// keep theirs, with one random draw (then every grid parameter keeps one value).
YAML::Node cut_to_two_points(const fs::path& spec) {
  YAML::Node root = YAML::LoadFile(spec.string());
  root["trials"] = 1;
  root["scenario"] = (spec.parent_path() / root["scenario"].as<std::string>()).string();
  YAML::Node parameters = root["parameters"];
  bool random = false;
  for (const auto& p : parameters) random = random || p["range"];
  int last_grid = -1;
  for (std::size_t i = 0; i < parameters.size(); ++i)
    if (parameters[i]["values"]) last_grid = static_cast<int>(i);
  for (std::size_t i = 0; i < parameters.size(); ++i) {
    YAML::Node p = parameters[i];
    if (!p["values"]) continue;
    const std::size_t keep = !random && static_cast<int>(i) == last_grid ? 2 : 1;
    YAML::Node values(YAML::NodeType::Sequence);
    for (std::size_t k = 0; k < keep && k < p["values"].size(); ++k)
      values.push_back(p["values"][k]);
    p["values"] = values;
  }
  if (random) {
    root["random_points"] = 2;
  } else {
    root.remove("random_points");
  }
  return root;
}

TEST(ShippedStudiesJobs, OneAndTwoJobsWriteTheSameFiles) {
  int studies = 0;
  for (const auto& entry : fs::directory_iterator(kStudies)) {
    if (entry.path().extension() != ".yaml") continue;
    const std::string name = entry.path().stem().string();
    SCOPED_TRACE(name);
    const ScratchDir dir("studies_jobs_" + name);
    const YAML::Node cut = cut_to_two_points(entry.path());
    YAML::Emitter out;
    out << cut;
    const fs::path spec = dir.write(name + ".yaml", std::string(out.c_str()) + "\n");
    for (const char* jobs : {"1", "2"}) {
      const CliResult r = run_cli("sweep '" + spec.string() + "' -o '" + (dir / jobs).string() +
                                  "' --jobs " + jobs + " --figures none");
      ASSERT_EQ(r.exit_code, 0) << r.err;
      ASSERT_NE(r.out.find("2 points (0 invalid) x 1 trial;"), std::string::npos) << r.out;
    }
    const auto one = files_of(dir / "1"), two = files_of(dir / "2");
    ASSERT_EQ(one.size(), two.size());
    for (const auto& [file, bytes] : one) {
      ASSERT_TRUE(two.count(file)) << file << " is missing with --jobs 2";
      EXPECT_TRUE(bytes == two.at(file)) << file << " differs between --jobs 1 and --jobs 2";
    }
    ++studies;
  }
  EXPECT_GE(studies, 4);  // approach, bump, cameras, distortion
}

}  // namespace
}  // namespace sm7::app
