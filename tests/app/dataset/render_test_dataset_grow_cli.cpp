// What a dataset's users do with it: grow it (raising `samples` keeps every sample made, byte for
// byte, and gives the files of a fresh run of the larger count; lowering it is refused), preview it
// with --samples, verify a sample with `sha256sum -c SHA256SUMS`, read its seeds as strings, and
// read a non-sharded run's message without a shard in it.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>

#include "app/dataset/files.hpp"
#include "core/seeds.hpp"
#include "support_cli.hpp"

namespace sm7::app {
namespace {

using namespace testing;  // run_cli, ScratchDir, read_text
namespace fs = std::filesystem;
using Json = nlohmann::json;

constexpr int kSeed = 11;

std::string spec_text(int samples) {
  return "name: grow\nseed: " + std::to_string(kSeed) + "\nsamples: " + std::to_string(samples) +
         "\nscene: " + SM7_SOURCE_DIR +
         "/scenes/paper/no_obstacle.yaml\n"
         "poses: {mode: joint_limits, theta1_deg: [-20, 60], theta2_deg: [-120, 0], d3_mm: [0, "
         "150]}\n"
         "cameras: {position_jitter_mm: 20}\n"
         "obstacles: {count: [0, 1], size_mm: [40, 120], distance_mm: [150, 500], "
         "occluded_share: 0.5}\n";
}

std::string q(const fs::path& p) {
  std::string s(1, '\'');
  s.append(p.string()).push_back('\'');
  return s;
}

// Every file under dir but provenance.json (what made the folder and when: differs from run to run).
std::map<std::string, std::string> files_of(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    const std::string name = fs::relative(e.path(), dir).string();
    if (e.is_regular_file() && name != "provenance.json") files[name] = read_text(e.path());
  }
  return files;
}

// Runs a shell command; its exit status and what it printed (both streams).
std::pair<int, std::string> shell(const std::string& command, const ScratchDir& dir) {
  const fs::path log = dir / "shell.log";
  const int status = std::system((command + " >" + q(log) + " 2>&1").c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, read_text(log)};
}

// A fresh run of 6 samples, shared by the tests.
class DatasetUse : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new ScratchDir("dataset-use");
    fs::create_directories(*dir_ / "fresh");
    const fs::path spec = dir_->write("fresh/grow.yaml", spec_text(6));
    const auto r = run_cli("dataset " + q(spec) + " -o " + q(fresh()));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    fresh_out_ = new std::string(r.out);
  }
  static void TearDownTestSuite() {
    delete dir_;
    delete fresh_out_;
  }
  static fs::path fresh() { return *dir_ / "fresh-out"; }
  static ScratchDir* dir_;
  static std::string* fresh_out_;
};
ScratchDir* DatasetUse::dir_ = nullptr;
std::string* DatasetUse::fresh_out_ = nullptr;

TEST_F(DatasetUse, GrowingKeepsEverySampleAndGivesTheFreshRunsFiles) {
  const ScratchDir dir("dataset-grow");
  fs::create_directories(dir / "spec");
  const fs::path spec = dir.write("spec/grow.yaml", spec_text(4));
  const auto first = run_cli("dataset " + q(spec) + " -o " + q(dir / "out"));
  ASSERT_EQ(first.exit_code, 0) << first.err;
  const auto before = files_of(dir / "out");

  dir.write("spec/grow.yaml", spec_text(6));  // the user raises `samples`
  const auto grown = run_cli("dataset " + q(spec) + " -o " + q(dir / "out"));
  ASSERT_EQ(grown.exit_code, 0) << grown.err;
  EXPECT_NE(grown.out.find("2 samples made, 4 already complete"), std::string::npos) << grown.out;
  // Every file of the first four samples is untouched...
  const auto after = files_of(dir / "out");
  int kept = 0;
  for (const auto& [name, bytes] : before) {
    if (name.rfind("samples/", 0) != 0) continue;
    ASSERT_TRUE(after.count(name)) << name;
    EXPECT_TRUE(after.at(name) == bytes) << name << " changed when the dataset grew";
    ++kept;
  }
  // Per sample: per camera its image, depth, mask and visible mask (3 × 4), labels, SHA256SUMS and the
  // manifest.
  EXPECT_EQ(kept, 4 * 15);
  // ...and the grown folder is, file for file, a fresh run of six (reports included).
  const auto fresh_files = files_of(fresh());
  EXPECT_EQ(after.size(), fresh_files.size());
  for (const auto& [name, bytes] : fresh_files) {
    ASSERT_TRUE(after.count(name)) << name << " is missing from the grown dataset";
    EXPECT_TRUE(after.at(name) == bytes) << name << " differs from a fresh run of 6";
  }

  // Lowering the count is refused before anything is written.
  const auto shrink = run_cli("dataset " + q(spec) + " --samples 3 -o " + q(dir / "out"));
  EXPECT_EQ(shrink.exit_code, 2);
  EXPECT_NE(shrink.err.find("grown, never shrunk"), std::string::npos) << shrink.err;
  EXPECT_NE(shrink.err.find("samples up to 5"), std::string::npos) << shrink.err;
  EXPECT_TRUE(files_of(dir / "out") == after);
}

TEST_F(DatasetUse, SamplesOptionPreviewsTheSameSamples) {
  const ScratchDir dir("dataset-preview");
  const auto r =
      run_cli("dataset " + q(*dir_ / "fresh/grow.yaml") + " --samples 2 -o " + q(dir / "preview"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("2 of 2 samples"), std::string::npos) << r.out;
  const Json dataset = Json::parse(read_text(dir / "preview" / kDatasetFile));
  EXPECT_EQ(dataset.at("samples").get<int>(), 2);
  EXPECT_EQ(dataset.at("spec_identity"),
            Json::parse(read_text(fresh() / kDatasetFile)).at("spec_identity"));
  for (int i = 0; i < 2; ++i) {
    const auto preview = files_of(dir / "preview" / sample_dir_name(i));
    EXPECT_TRUE(preview == files_of(fresh() / sample_dir_name(i))) << i;
    EXPECT_EQ(preview.size(), 15u);
  }
  EXPECT_FALSE(fs::exists(dir / "preview" / sample_dir_name(2)));
  for (const char* bad : {"0", "-3", "1000001", "x"}) {
    const auto b = run_cli("dataset " + q(*dir_ / "fresh/grow.yaml") + " --samples " + bad +
                           " -o " + q(dir / bad));
    EXPECT_EQ(b.exit_code, 2) << bad;
    EXPECT_NE(b.err.find("--samples"), std::string::npos) << b.err;
    EXPECT_FALSE(fs::exists(dir / bad)) << bad;
  }
}

// sha256sum (coreutils) verifies every sample from its SHA256SUMS, and the manifest holds the same
// digests; a damaged file fails the check.
TEST_F(DatasetUse, Sha256sumVerifiesEverySample) {
  const ScratchDir dir("dataset-sha");
  for (int i = 0; i < 6; ++i) {
    const fs::path sample = fresh() / sample_dir_name(i);
    const auto [status, out] =
        shell("cd " + q(sample) + " && sha256sum -c --strict SHA256SUMS", dir);
    EXPECT_EQ(status, 0) << out;
    EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 13) << out;  // 3 cameras × 4 images, labels
    EXPECT_NE(out.find("labels.json: OK"), std::string::npos) << out;
    // The manifest's digest of each file is sha256sum's.
    const Json manifest = Json::parse(read_text(sample / kManifestFile));
    ASSERT_EQ(manifest.at("files").size(), 14u);  // and SHA256SUMS
    for (const Json& f : manifest.at("files")) {
      const std::string name = f.at("name").get<std::string>();
      const auto [st, digest] = shell("sha256sum " + q(sample / name), dir);
      ASSERT_EQ(st, 0) << digest;
      EXPECT_EQ(digest.substr(0, 64), f.at("sha256").get<std::string>()) << name;
      EXPECT_EQ(f.at("bytes").get<std::uintmax_t>(), fs::file_size(sample / name)) << name;
    }
  }
  fs::copy(fresh() / sample_dir_name(0), dir / "damaged");
  { std::ofstream(dir / "damaged" / "cam_right.png", std::ios::app) << "x"; }
  const auto [status, out] =
      shell("cd " + q(dir / "damaged") + " && sha256sum -c --strict SHA256SUMS", dir);
  EXPECT_NE(status, 0) << out;
  EXPECT_NE(out.find("cam_right.png: FAILED"), std::string::npos) << out;
}

// Seeds are strings of decimal digits in dataset.json and labels.json, the spec's seed and each
// sample's derive_seed(seed, {index}).
TEST_F(DatasetUse, SeedsAreStrings) {
  const Json dataset = Json::parse(read_text(fresh() / kDatasetFile));
  ASSERT_TRUE(dataset.at("seed").is_string()) << dataset.dump();
  EXPECT_EQ(dataset.at("seed").get<std::string>(), std::to_string(kSeed));
  for (int i = 0; i < 6; ++i) {
    const Json labels = Json::parse(read_text(fresh() / sample_dir_name(i) / kLabelsFile));
    ASSERT_TRUE(labels.at("seed").is_string()) << i;
    EXPECT_EQ(labels.at("seed").get<std::string>(),
              std::to_string(derive_seed(kSeed, {static_cast<std::uint64_t>(i)})));
  }
}

TEST_F(DatasetUse, ANonShardedRunNamesNoShard) {
  EXPECT_NE(fresh_out_->find("dataset grow: 6 samples made"), std::string::npos) << *fresh_out_;
  EXPECT_EQ(fresh_out_->find("shard"), std::string::npos) << *fresh_out_;
  const ScratchDir dir("dataset-shard-msg");
  const auto r =
      run_cli("dataset " + q(*dir_ / "fresh/grow.yaml") + " --shard 1/3 -o " + q(dir / "s1"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("dataset grow, shard 1/3: 2 samples made"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace sm7::app
