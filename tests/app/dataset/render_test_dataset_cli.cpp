// The dataset command end to end on a small spec (6 samples, 18 images): three shards merged give
// exactly the files of one unsharded run, whatever --jobs; an interrupted run (killed from outside
// once two samples are complete, one of them then damaged, a half-written sample folder left behind)
// resumes to the same files; a full disk is a clear error that leaves no half-written sample; --force replaces a folder
// of another spec.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <thread>

#include <nlohmann/json.hpp>

#include "app/dataset/files.hpp"
#include "support_cli.hpp"
#include "support_csv.hpp"

namespace sm7::app {
namespace {

using namespace testing;  // run_cli, ScratchDir, ScopedEnv, read_text, read_csv, kPaperScene
namespace fs = std::filesystem;

std::string small_spec(int seed = 5) {
  return "name: small\nseed: " + std::to_string(seed) + "\nsamples: 6\nscene: " + SM7_SOURCE_DIR +
         "/scenes/paper/no_obstacle.yaml\n"
         "poses: {mode: joint_limits, theta1_deg: [-20, 60], theta2_deg: [-120, 0], d3_mm: [0, "
         "150]}\n"
         "cameras: {position_jitter_mm: 20, fovy_scale: [0.95, 1.05]}\n"
         "lighting: {headlight_scale: [0.7, 1.3]}\n"
         "obstacles: {count: [0, 2], shapes: [box, sphere, cylinder], size_mm: [40, 120], "
         "distance_mm: [150, 500], "
         "occluded_share: 0.6}\n";
}

// Every file under dir (relative path -> bytes) but provenance.json (what made the folder and when:
// it differs from run to run, and its own tests are in tests/app/cli/render_test_provenance_cli.cpp).
std::map<std::string, std::string> files_of(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    const std::string name = fs::relative(e.path(), dir).string();
    if (e.is_regular_file() && name != "provenance.json") files[name] = read_text(e.path());
  }
  return files;
}

void expect_same_files(const fs::path& a, const fs::path& b) {
  const auto fa = files_of(a), fb = files_of(b);
  EXPECT_EQ(fa.size(), fb.size());
  for (const auto& [name, bytes] : fa) {
    const auto it = fb.find(name);
    if (it == fb.end()) {
      ADD_FAILURE() << name << " is missing from " << b;
    } else {
      EXPECT_TRUE(it->second == bytes) << name << " differs between " << a << " and " << b;
    }
  }
}

// Shell-quoted. (Built by appending: GCC 12 warns falsely (-Wrestrict) on "'" + std::string.)
std::string q(const fs::path& p) {
  std::string s(1, '\'');
  s.append(p.string()).push_back('\'');
  return s;
}

// One unsharded run, shared by the tests (~2-4 s).
class DatasetCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new ScratchDir("dataset-cli");
    spec_ = dir_->write("small.yaml", small_spec());
    const auto r = run_cli("dataset " + q(spec_) + " -o " + q(*dir_ / "full"));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    ASSERT_NE(r.out.find("images/s"), std::string::npos) << r.out;
  }
  static void TearDownTestSuite() { delete dir_; }
  static fs::path full() { return *dir_ / "full"; }

  static ScratchDir* dir_;
  static fs::path spec_;
};
ScratchDir* DatasetCli::dir_ = nullptr;
fs::path DatasetCli::spec_;

TEST_F(DatasetCli, WritesEveryFile) {
  for (const char* f : {"dataset.json", "annotations.json", "labels.csv", "summary.csv",
                        "summary.json", "summary_data.csv", "summary.png"}) {
    EXPECT_TRUE(fs::is_regular_file(full() / f)) << f;
  }
  for (int i = 0; i < 6; ++i) {
    const fs::path s = full() / "samples" / ("00000" + std::to_string(i));
    for (const char* f :
         {"cam_left.png", "cam_centre.png", "cam_right.png", "labels.json", "manifest.json",
          "cam_left_depth.png", "cam_left_mask.png", "cam_left_mask_visib.png"}) {
      EXPECT_TRUE(fs::is_regular_file(s / f)) << s / f;
    }
  }
  // The BOP folder (read back field by field by tests/dataset_formats/).
  for (const char* f :
       {"camera.json", "models/models_info.json", "models/obj_000001.ply", "models/obj_000001.png",
        "train/000002/scene_camera.json", "train/000002/scene_gt.json",
        "train/000002/scene_gt_info.json", "train/000002/gray/000005.png",
        "train/000002/depth/000005.png", "train/000002/mask/000005_000000.png",
        "train/000002/mask_visib/000005_000000.png"}) {
    EXPECT_TRUE(fs::is_regular_file(full() / "bop" / f)) << f;
  }
  // One labels.csv row per image, plus the header.
  const std::string csv = read_text(full() / "labels.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 18);
  // The detected pixel under steps.csv's name, equal to labels.json's detection (6 decimals).
  int detected = 0;
  for (const CsvRow& row : read_csv(full() / "labels.csv")) {
    const nlohmann::json labels = nlohmann::json::parse(
        read_text(full() / fs::path(row.at("image")).parent_path() / "labels.json"));
    for (const nlohmann::json& cam : labels.at("cameras")) {
      if (cam.at("name") != row.at("camera")) continue;
      const nlohmann::json& det = cam.at("detection");
      EXPECT_EQ(row.at("detected") == "1", !det.is_null()) << row.at("image");
      if (det.is_null()) continue;
      ++detected;
      EXPECT_NEAR(std::stod(row.at("detected_x_px")), det["centre_px"][0].get<double>(), 1e-6);
      EXPECT_NEAR(std::stod(row.at("detected_y_px")), det["centre_px"][1].get<double>(), 1e-6);
    }
  }
  EXPECT_GT(detected, 0);
}

// annotations.json against the samples' labels: ids from (index, camera), one annotation per image
// with some of the tag visible, v from the ray casts, visib_fract copied; summary.json's share from the
// visible fractions.
TEST_F(DatasetCli, CocoAndSummaryAgreeWithTheLabels) {
  using Json = nlohmann::json;
  const Json coco = Json::parse(read_text(full() / "annotations.json"));
  ASSERT_EQ(coco.at("images").size(), 18u);
  ASSERT_EQ(coco.at("categories").size(), 1u);
  EXPECT_EQ(coco["categories"][0]["name"], "tag");
  EXPECT_EQ(coco["categories"][0]["keypoints"].size(), 5u);
  std::map<long, Json> annotations;
  for (const Json& a : coco.at("annotations")) annotations[a.at("image_id").get<long>()] = a;
  int hidden_samples = 0;
  for (int i = 0; i < 6; ++i) {
    const Json labels =
        Json::parse(read_text(full() / "samples" / ("00000" + std::to_string(i)) / "labels.json"));
    bool hidden = false;
    for (int c = 0; c < 3; ++c) {
      const Json& cam = labels.at("cameras")[c];
      const long id = i * 3 + c + 1;
      const Json& image = coco["images"][id - 1];
      EXPECT_EQ(image.at("id").get<long>(), id);
      EXPECT_EQ(image.at("file_name").get<std::string>(),
                "samples/00000" + std::to_string(i) + "/" + cam.at("image").get<std::string>());
      hidden = hidden || cam.at("visib_fract").get<double>() < 1.0;
      ASSERT_EQ(annotations.count(id), cam.at("tag_pixels_visible").get<long>() > 0 ? 1u : 0u)
          << id;
      if (!annotations.count(id)) continue;
      const Json& a = annotations[id];
      EXPECT_EQ(a.at("visib_fract"), cam.at("visib_fract"));
      std::vector<Json> points{cam.at("P")};
      for (const Json& corner : cam.at("tag_corners")) points.push_back(corner);
      for (int k = 0; k < 5; ++k) {
        const int v = a.at("keypoints")[3 * k + 2].get<int>();
        EXPECT_EQ(v, !points[k].at("in_image").get<bool>() ? 0
                     : points[k].at("visible").get<bool>() ? 2
                                                           : 1);
        if (v > 0) {
          EXPECT_EQ(a["keypoints"][3 * k], points[k]["pixel_px"][0]);
        }
      }
    }
    hidden_samples += hidden ? 1 : 0;
  }
  const Json summary = Json::parse(read_text(full() / "summary.json"));
  EXPECT_EQ(summary.at("samples_with_tag_hidden").get<int>(), hidden_samples);
  EXPECT_GT(hidden_samples, 0) << "the spec asks for 60 % occluded samples";
}

// The summary figure's data against summary.json: one row per visible-fraction bin with the same
// numbers, to the bit.
TEST_F(DatasetCli, SummaryFigureDataHoldSummaryJsonsBins) {
  using Json = nlohmann::json;
  const Json summary = Json::parse(read_text(full() / "summary.json"));
  const auto rows = read_csv(full() / "summary_data.csv");
  const Json& bins = summary.at("by_visib_fract");
  ASSERT_EQ(rows.size(), bins.size());
  int images = 0;
  for (std::size_t b = 0; b < rows.size(); ++b) {
    EXPECT_EQ(rows[b].at("dataset"), "small");
    for (const char* column :
         {"visib_fract_lo", "visib_fract_hi", "images", "detected", "detection_rate",
          "centre_error_mean_px", "centre_error_median_px", "centre_error_max_px"}) {
      const Json& v = bins[b].at(column);
      const double csv = csv_number(rows[b].at(column));
      if (v.is_null()) {
        EXPECT_TRUE(std::isnan(csv)) << b << " " << column;
      } else {
        EXPECT_EQ(csv, v.get<double>()) << b << " " << column;
      }
    }
    images += bins[b].at("images").get<int>();
  }
  EXPECT_EQ(images, summary.at("images_with_tag").get<int>());
}

// summary.json's hidden images split by what hides the tag, against the samples' labels: an image
// whose occluders name an obstacle is in hidden_by_obstacle, one hidden only by the robot's tool in
// hidden_by_robot_only; counts, detections and least visible fractions are exact (integers, and a
// visible fraction copied from the labels), and the two parts' bins below 1 add up to the dataset's.
TEST_F(DatasetCli, HiddenImagesSplitByWhatHidesTheTag) {
  using Json = nlohmann::json;
  struct Part {
    int images = 0;
    double least = 2.0;
    int bin_images[11] = {}, bin_detected[11] = {};
  } obstacle, robot;
  for (int i = 0; i < 6; ++i) {
    const Json labels =
        Json::parse(read_text(full() / "samples" / ("00000" + std::to_string(i)) / "labels.json"));
    for (const Json& cam : labels.at("cameras")) {
      const double v = cam.at("visib_fract").get<double>();
      bool by_obstacle = false;
      for (const Json& o : cam.at("occluders"))
        by_obstacle = by_obstacle || o.at("name").get<std::string>() != "robot";
      if (!by_obstacle && v == 1.0) continue;
      Part& p = by_obstacle ? obstacle : robot;
      // the bins written out: [k/10, (k+1)/10) for v < 1
      int bin = 0;
      while (bin < 9 && v >= (bin + 1) / 10.0) ++bin;
      ++p.images, p.least = std::min(p.least, v);
      ++p.bin_images[bin];
      p.bin_detected[bin] += cam.at("detection").is_null() ? 0 : 1;
    }
  }
  const Json summary = Json::parse(read_text(full() / "summary.json"));
  for (const auto& [key, p] : {std::pair<const char*, const Part&>{"hidden_by_obstacle", obstacle},
                               {"hidden_by_robot_only", robot}}) {
    const Json& part = summary.at(key);
    EXPECT_EQ(part.at("images").get<int>(), p.images) << key;
    if (p.images == 0) {
      EXPECT_TRUE(part.at("visib_fract_min").is_null()) << key;
    } else {
      EXPECT_EQ(part.at("visib_fract_min").get<double>(), p.least) << key;
    }
    const Json& bins = part.at("by_visib_fract");
    ASSERT_EQ(bins.size(), 11u) << key;
    for (int b = 0; b < 11; ++b) {
      EXPECT_EQ(bins[b].at("images").get<int>(), p.bin_images[b]) << key << " " << b;
      EXPECT_EQ(bins[b].at("detected").get<int>(), p.bin_detected[b]) << key << " " << b;
    }
  }
  for (int b = 0; b < 10; ++b) {
    EXPECT_EQ(summary.at("by_visib_fract")[b].at("images").get<int>(),
              obstacle.bin_images[b] + robot.bin_images[b])
        << b;
  }
  // the small spec's seed gives both parts (an obstacle in some images, the tool alone in another)
  EXPECT_GT(obstacle.images, 0);
  EXPECT_GT(robot.images, 0);
}

// A machine without matplotlib: the same dataset, exit status 0, one note on stderr, no figure.
TEST_F(DatasetCli, WithoutMatplotlibTheSameFilesAndOneNote) {
  const ScratchDir dir("dataset-no-mpl");
  CliResult r;
  {
    const ScopedEnv env("SM7_PYTHON", python_without_matplotlib(dir).c_str());
    r = run_cli("dataset " + q(spec_) + " -o " + q(dir / "out"));
  }
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(count_of(r.err, "figures skipped"), 1) << r.err;
  EXPECT_NE(r.err.find("apt-get install python3-matplotlib"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "out/summary.png"));
  fs::copy_file(full() / "summary.png", dir / "out/summary.png");
  expect_same_files(full(), dir / "out");
}

TEST_F(DatasetCli, ShardsMergeToTheUnshardedRun) {
  const ScratchDir dir("dataset-shards");
  for (int k = 0; k < 3; ++k) {
    // Shard 1 with two worker processes: the files do not depend on --jobs.
    const std::string shard = std::string(1, 's') + std::to_string(k);
    const auto r = run_cli("dataset " + q(spec_) + " -o " + q(dir / shard) + " --shard " +
                           std::to_string(k) + "/3" + (k == 1 ? " --jobs 2" : ""));
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  EXPECT_TRUE(fs::is_directory(dir / "s1" / "samples" / "000001"));
  EXPECT_TRUE(fs::is_directory(dir / "s1" / "samples" / "000004"));
  EXPECT_FALSE(fs::exists(dir / "s1" / "samples" / "000000"));
  const auto m = run_cli("dataset-merge " + q(dir / "s0") + " " + q(dir / "s1") + " " +
                         q(dir / "s2") + " -o " + q(dir / "merged"));
  ASSERT_EQ(m.exit_code, 0) << m.err;
  expect_same_files(full(), dir / "merged");
  // Two of the three shards are not a dataset.
  const auto partial =
      run_cli("dataset-merge " + q(dir / "s0") + " " + q(dir / "s1") + " -o " + q(dir / "partial"));
  EXPECT_EQ(partial.exit_code, 2);
  EXPECT_NE(partial.err.find("samples are missing"), std::string::npos) << partial.err;
}

TEST_F(DatasetCli, ResumesAnInterruptedRun) {
  const ScratchDir dir("dataset-resume");
  const fs::path cut = dir / "cut";
  // A real run, killed from outside (SIGKILL, as a lost node would be) as soon as its second sample
  // is complete: a sample folder appears whole, by a rename, once its manifest is written.
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    std::freopen("/dev/null", "w", stdout);
    std::freopen("/dev/null", "w", stderr);
    ::execl(SM7_CLI, SM7_CLI, "dataset", spec_.c_str(), "-o", cut.c_str(), nullptr);
    ::_exit(127);
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  int status = 0;
  bool exited = false;
  while (!fs::exists(cut / "samples" / "000001" / "manifest.json") &&
         std::chrono::steady_clock::now() < deadline) {
    if (::waitpid(pid, &status, WNOHANG) == pid) {
      exited = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  if (!exited) {
    ::kill(pid, SIGKILL);
    ::waitpid(pid, &status, 0);
  }
  ASSERT_TRUE(WIFSIGNALED(status)) << "the run ended before it could be interrupted";
  int complete = 0;
  for (int i = 0; i < 6; ++i) complete += fs::exists(cut / sample_dir_name(i) / "manifest.json");
  ASSERT_GE(complete, 2);
  ASSERT_LT(complete, 6);
  EXPECT_FALSE(fs::exists(cut / "annotations.json"));
  // A sample whose image no longer matches its labels, and a half-written sample folder.
  { std::ofstream(cut / "samples" / "000001" / "cam_left.png", std::ios::app) << "x"; }
  fs::create_directories(cut / "samples" / ".tmp-000003-999");
  { std::ofstream(cut / "samples" / ".tmp-000003-999" / "cam_left.png") << "half"; }
  const auto r = run_cli("dataset " + q(spec_) + " -o " + q(cut));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // Sample 1 was damaged, so it is made again with the samples the kill left undone.
  const std::string expected = std::to_string(6 - (complete - 1)) + " samples made, " +
                               std::to_string(complete - 1) + " already complete";
  EXPECT_NE(r.out.find(expected), std::string::npos) << r.out;
  expect_same_files(full(), cut);
  // Run again: nothing to do, same files.
  const auto again = run_cli("dataset " + q(spec_) + " -o " + q(cut));
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_NE(again.out.find("0 samples made, 6 already complete"), std::string::npos) << again.out;
  // No rate of nothing ("0 images in 0.0 s: 0.00 images/s"): what there was to do, in words.
  EXPECT_NE(again.out.find("no images to make"), std::string::npos) << again.out;
  EXPECT_EQ(again.out.find("images/s"), std::string::npos) << again.out;
  expect_same_files(full(), cut);
}

// Killed in the report phase (after the samples, before or while the dataset-level files are
// renamed into place): the folder holds a temporary of a report and lacks the report itself. The
// re-run removes its own temporaries and gives the files of a clean run.
TEST_F(DatasetCli, ResumesAKillDuringTheReportPhase) {
  const ScratchDir dir("dataset-report-kill");
  const fs::path out = dir / "out";
  fs::copy(full(), out, fs::copy_options::recursive);
  fs::remove(out / "annotations.json");
  fs::remove(out / "summary.json");
  dir.write("out/.tmp-annotations.json-4242", "{\"images\": [");
  dir.write("out/.tmp-summary.csv-4243", "visib");
  const auto r = run_cli("dataset " + q(spec_) + " -o " + q(out));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  expect_same_files(full(), out);
}

// Killed just before the first dataset.json was renamed into place: the folder holds only its
// temporary. The re-run recognises its own half-made folder and makes the dataset.
TEST_F(DatasetCli, ResumesAKillBeforeTheDatasetFileWasCommitted) {
  const ScratchDir dir("dataset-first-kill");
  const fs::path out = dir / "out";
  dir.write("out/.tmp-dataset.json-4242", "{\"format\":");
  const auto r = run_cli("dataset " + q(spec_) + " -o " + q(out));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  expect_same_files(full(), out);
}

TEST_F(DatasetCli, AnotherSpecIsRefusedUnlessForced) {
  const ScratchDir dir("dataset-force");
  const fs::path other = dir.write("other.yaml", small_spec(6));
  fs::copy(full(), dir / "out", fs::copy_options::recursive);
  const auto r = run_cli("dataset " + q(other) + " -o " + q(dir / "out"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("not a previous run of this spec, but of small"), std::string::npos)
      << r.err;
  expect_same_files(full(), dir / "out");
  const auto f = run_cli("dataset " + q(other) + " -o " + q(dir / "out") + " --force --shard 0/6");
  ASSERT_EQ(f.exit_code, 0) << f.err;
  EXPECT_TRUE(fs::exists(dir / "out" / "samples" / "000000"));
  EXPECT_FALSE(fs::exists(dir / "out" / "samples" / "000001"))
      << "the other spec's samples are gone";
}

TEST_F(DatasetCli, AFullDiskIsAClearError) {
  const ScratchDir dir("dataset-full");
  // Files limited to 16 KiB (an image is ~40 KiB): every write of a PNG fails as on a full disk
  // (EFBIG instead of ENOSPC; SIGXFSZ ignored so that the write returns the error).
  const std::string command = "bash -c \"trap '' XFSZ; ulimit -f 16; '" SM7_CLI "' dataset " +
                              q(spec_) + " -o " + q(dir / "out") + "\" >" + q(dir / "log") +
                              " 2>&1";
  const int status = std::system(command.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 2);
  const std::string log = read_text(dir / "log");
  EXPECT_NE(log.find("cannot be written"), std::string::npos) << log;
  EXPECT_NE(log.find("disk full"), std::string::npos) << log;
  // Nothing half-written: no sample folder, no temporary folder; nothing was made, so the folder
  // the run created is gone.
  EXPECT_FALSE(fs::exists(dir / "out"));
}

}  // namespace
}  // namespace sm7::app
