// BOP's object ids when a dataset with drawn tag sizes grows (docs/datasets.md, "BOP"): the
// appearance spec (scenes/datasets/appearance.yaml, each sample its own tag size) at a reduced image
// size, grown by one sample whose tag is smaller than an existing one (so that numbering objects by
// size would renumber them). Every file of the smaller dataset is kept byte for byte, but for the
// files that list every image or object, whose old entries are kept; obj_id is 1 + the index of the
// first sample with the tag's size; the grown folder is a fresh run's, and sharded + merged is the
// same.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "support_cli.hpp"

namespace sm7::app {
namespace {

using testing::read_text;
using testing::run_cli;
using testing::ScratchDir;
namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

constexpr int kSamples = 3;  // grown to kSamples + 1

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

// The appearance spec with `samples` samples, its scene named by absolute path (the copy lives in
// a scratch folder) and every camera at 320 x 240 (cameras.resolution_px).
std::string appearance_spec(int samples) {
  std::string s = read_text(fs::path(SM7_SOURCE_DIR) / "scenes/datasets/appearance.yaml");
  s = replaced(s, "\nsamples: 300\n", "\nsamples: " + std::to_string(samples) + "\n");
  s = replaced(s, "\nscene: ../paper/no_obstacle.yaml",
               std::string("\nscene: ") + SM7_SOURCE_DIR + "/scenes/paper/no_obstacle.yaml");
  return replaced(s, "\ncameras:\n", "\ncameras:\n  resolution_px: [320, 240]\n");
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

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

std::string q(const fs::path& p) {
  return "'" + p.string() + "'";
}

void make(const fs::path& spec, const fs::path& out, const std::string& extra = "") {
  const auto r = run_cli("dataset " + q(spec) + " -o " + q(out) + " --figures none" + extra);
  ASSERT_EQ(r.exit_code, 0) << r.err;
}

TEST(BopGrow, ObjectIdsAndFilesStayWhenTheAppearanceDatasetGrows) {
  const ScratchDir dir("dataset-bop-grow");
  const fs::path spec = dir.write("spec/appearance.yaml", appearance_spec(kSamples));
  ASSERT_NO_FATAL_FAILURE(make(spec, dir / "grown"));
  const auto before = files_of(dir / "grown");
  dir.write("spec/appearance.yaml", appearance_spec(kSamples + 1));
  ASSERT_NO_FATAL_FAILURE(make(spec, dir / "grown"));
  const auto after = files_of(dir / "grown");

  // Every sample's tag size (tag_model.size_mm), from the native labels.
  std::vector<Json> sizes;
  for (int i = 0; i <= kSamples; ++i) {
    char name[32];
    std::snprintf(name, sizeof(name), "samples/%06d/labels.json", i);
    sizes.push_back(Json::parse(after.at(name)).at("tag_model").at("size_mm"));
  }
  // The test means something only if the new tag is not the largest: numbering by size would then
  // have moved an existing object's id.
  const auto side = [&](int i) { return sizes[i][0].get<double>(); };
  bool smaller = false;
  for (int i = 0; i < kSamples; ++i) smaller = smaller || side(kSamples) < side(i);
  ASSERT_TRUE(smaller) << "sample " << kSamples << "'s tag is the largest; choose another count";

  // Files that list every image (per scene) or every object gain the new entries and keep the old
  // ones as they were; every other file of the smaller dataset is kept byte for byte.
  int kept = 0, listed = 0;
  for (const auto& [name, bytes] : before) {
    if (name.rfind("samples/", 0) != 0 && name.rfind("bop/", 0) != 0) continue;  // the reports
    ASSERT_TRUE(after.count(name)) << name;
    if (ends_with(name, "/scene_camera.json") || ends_with(name, "/scene_gt.json") ||
        ends_with(name, "/scene_gt_info.json") || name == "bop/models/models_info.json") {
      const Json old = Json::parse(bytes), grown = Json::parse(after.at(name));
      for (const auto& [key, value] : old.items())
        EXPECT_EQ(grown.at(key), value) << name << " [" << key << "] changed when the dataset grew";
      ++listed;
    } else {
      EXPECT_TRUE(after.at(name) == bytes) << name << " changed when the dataset grew";
      ++kept;
    }
  }
  EXPECT_EQ(listed, 3 * 3 + 1);  // 3 scenes' 3 files, models_info.json
  // Per sample 15 files; per object (each sample's size its own) a PLY and its texture;
  // camera.json, dataset_info.md and the folder's output marker; per scene and image the image,
  // depth, mask and visible mask.
  EXPECT_EQ(kept, kSamples * 15 + kSamples * 2 + 3 + 3 * kSamples * 4);

  // obj_id = 1 + the first index with the image's tag size; models_info and the PLYs hold exactly
  // those objects, of their sizes.
  std::map<int, Json> objects;
  for (int c = 0; c < 3; ++c) {
    char name[64];
    std::snprintf(name, sizeof(name), "bop/train/%06d/scene_gt.json", c);
    const Json gt = Json::parse(after.at(name));
    for (int i = 0; i <= kSamples; ++i) {
      int first = i;
      for (int j = 0; j < i; ++j)
        if (sizes[j] == sizes[i]) first = std::min(first, j);
      EXPECT_EQ(gt.at(std::to_string(i)).at(0).at("obj_id").get<int>(), first + 1) << c << " " << i;
      objects[first + 1] = sizes[i];
    }
  }
  const Json info = Json::parse(after.at("bop/models/models_info.json"));
  ASSERT_EQ(info.size(), objects.size()) << info.dump();
  for (const auto& [id, size] : objects) {
    const Json& m = info.at(std::to_string(id));
    EXPECT_EQ(m.at("size_x"), size[0]) << id;
    EXPECT_EQ(m.at("size_y"), size[1]) << id;
    EXPECT_EQ(m.at("size_z"), size[2]) << id;
    char ply[64];
    std::snprintf(ply, sizeof(ply), "bop/models/obj_%06d.ply", id);
    EXPECT_TRUE(after.count(ply)) << ply;
  }

  // The grown folder is a fresh run of the larger count, and so are two shards merged.
  ASSERT_NO_FATAL_FAILURE(make(spec, dir / "fresh"));
  for (int k = 0; k < 2; ++k)
    ASSERT_NO_FATAL_FAILURE(
        make(spec, dir / ("shard" + std::to_string(k)), " --shard " + std::to_string(k) + "/2"));
  const auto merge = run_cli("dataset-merge " + q(dir / "shard0") + " " + q(dir / "shard1") +
                             " -o " + q(dir / "merged") + " --figures none");
  ASSERT_EQ(merge.exit_code, 0) << merge.err;
  const auto fresh = files_of(dir / "fresh");
  const auto same_as_fresh = [&](const std::map<std::string, std::string>& files,
                                 const std::string& what) {
    EXPECT_EQ(files.size(), fresh.size()) << what;
    for (const auto& [name, bytes] : fresh) {
      ASSERT_TRUE(files.count(name)) << name << " is missing from the " << what << " folder";
      EXPECT_TRUE(files.at(name) == bytes) << name << " differs in the " << what << " folder";
    }
  };
  same_as_fresh(after, "grown");
  same_as_fresh(files_of(dir / "merged"), "merged");
}

}  // namespace
}  // namespace sm7::app
