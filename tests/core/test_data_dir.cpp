// core/: where the programs find their data. $SM7_DATA_DIR first, then an installed share/sm7sim
// beside the binary (bin/ or lib/python3/dist-packages/sm7/), then a build tree's marker naming the
// source tree, and an error naming what was looked for when none exists.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <stdexcept>

#include "core/data_dir.hpp"

namespace sm7 {
namespace {
namespace fs = std::filesystem;

class DataDir : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ =
        fs::temp_directory_path() / ("sm7_data_dir_test_" + std::to_string(std::random_device{}()));
    fs::create_directories(root_);
  }
  void TearDown() override { fs::remove_all(root_); }
  fs::path make(const fs::path& relative) {
    fs::create_directories(root_ / relative);
    return root_ / relative;
  }
  fs::path root_;
};

TEST_F(DataDir, TheEnvironmentComesFirst) {
  make("usr/share/sm7sim");
  EXPECT_EQ(find_data_dir("/elsewhere", make("usr/bin")), "/elsewhere");
}

TEST_F(DataDir, AnEmptyEnvironmentValueCountsAsUnset) {
  make("usr/share/sm7sim");
  EXPECT_EQ(find_data_dir("", make("usr/bin")), (root_ / "usr/share/sm7sim").string());
}

TEST_F(DataDir, AProgramFindsTheShareFolderOfItsPrefix) {
  make("opt/x/share/sm7sim");
  EXPECT_EQ(find_data_dir(nullptr, make("opt/x/bin")), (root_ / "opt/x/share/sm7sim").string());
}

TEST_F(DataDir, ThePythonModuleFindsTheShareFolderOfItsPrefix) {
  make("p/share/sm7sim");
  EXPECT_EQ(find_data_dir(nullptr, make("p/lib/python3/dist-packages/sm7")),
            (root_ / "p/share/sm7sim").string());
}

TEST_F(DataDir, ABuildTreeFindsItsSourceTreeThroughTheMarkerAbove) {
  const fs::path build = make("src/build");
  std::ofstream(build / kBuildTreeMarker) << (root_ / "src").string() << "\n";
  EXPECT_EQ(find_data_dir(nullptr, build), (root_ / "src").string());
  EXPECT_EQ(find_data_dir(nullptr, make("src/build/tests/app")), (root_ / "src").string());
}

TEST_F(DataDir, AnInstalledShareFolderWinsOverABuildTree) {
  const fs::path build = make("src/build");
  std::ofstream(build / kBuildTreeMarker) << (root_ / "src").string() << "\n";
  make("src/build/prefix/share/sm7sim");
  EXPECT_EQ(find_data_dir(nullptr, make("src/build/prefix/bin")),
            (root_ / "src/build/prefix/share/sm7sim").string());
}

TEST_F(DataDir, NothingFoundNamesWhatWasLookedFor) {
  try {
    find_data_dir(nullptr, make("lonely/bin"));
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("SM7_DATA_DIR"), std::string::npos) << what;
    EXPECT_NE(what.find((root_ / "lonely/share/sm7sim").string()), std::string::npos) << what;
    EXPECT_NE(what.find(kBuildTreeMarker), std::string::npos) << what;
  }
}

TEST(DataDirOfThisBuild, TheTestProgramFindsTheSourceTreesModels) {
  EXPECT_TRUE(fs::exists(fs::path(models_dir()) / "sm7.xml")) << models_dir();
  EXPECT_EQ(fs::path(data_dir()), fs::path(SM7_SOURCE_DIR));
}

}  // namespace
}  // namespace sm7
