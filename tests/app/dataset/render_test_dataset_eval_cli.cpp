// `dataset-eval` end to end on a small dataset: with the built-in detector it reproduces the
// dataset's summary.csv; the labels' own detections given as a COCO results file score the same;
// its AP, and that of detections built to chosen OKS values, are COCO's AP computed here by its
// definition; the ground-truth keypoints as detections score AP 1; a bad --detections file is
// refused with exit 2 naming the file and the key; an unknown --format is refused before anything
// is written. The built-in run's detections file reads back to the same numbers, and every
// annotation's segmentation rasterises by COCO's rule to its visible mask.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "support_cli.hpp"
#include "support_coco_raster.hpp"
#include "support_csv.hpp"

namespace sm7::app {
namespace {

using namespace testing;  // run_cli, ScratchDir, read_text
namespace fs = std::filesystem;
using Json = nlohmann::json;

std::string q(const fs::path& p) {
  std::string s(1, '\'');
  s.append(p.string()).push_back('\'');
  return s;
}

class DatasetEvalCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new ScratchDir("dataset-eval");
    const fs::path spec = dir_->write(
        "eval.yaml",
        "name: eval\nseed: 3\nsamples: 5\nscene: " + std::string(SM7_SOURCE_DIR) +
            "/scenes/paper/no_obstacle.yaml\n"
            "poses: {mode: joint_limits, theta1_deg: [-20, 60], theta2_deg: [-120, 0], d3_mm: [0, "
            "150]}\n"
            "obstacles: {count: [0, 2], shapes: [box, sphere], size_mm: [40, 120], distance_mm: "
            "[150, 500], occluded_share: 0.6}\n");
    const auto r = run_cli("dataset " + q(spec) + " -o " + q(ds()) + " --figures none");
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  static void TearDownTestSuite() { delete dir_; }
  static fs::path ds() { return *dir_ / "ds"; }
  static Json eval(const std::string& args, const fs::path& out) {
    const auto r = run_cli("dataset-eval " + q(ds()) + " -o " + q(out) + " " + args);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return Json::parse(read_text(out / "evaluation.json"));
  }
  // Every image's native detection (labels.json) as a COCO keypoint result.
  static Json native_results() {
    const Json coco = Json::parse(read_text(ds() / "annotations.json"));
    Json results = Json::array();
    for (const Json& im : coco.at("images")) {
      const std::string file = im.at("file_name");
      const Json labels =
          Json::parse(read_text(ds() / fs::path(file).parent_path() / "labels.json"));
      for (const Json& cam : labels.at("cameras")) {
        if (cam.at("name") != im.at("camera") || cam.at("detection").is_null()) continue;
        const Json& d = cam["detection"];
        Json kp = {d["centre_px"][0], d["centre_px"][1], 2};
        for (const Json& c : d["corners_px"]) kp.insert(kp.end(), {c[0], c[1], 2});
        results.push_back({{"image_id", im["id"]},
                           {"category_id", 1},
                           {"keypoints", kp},
                           {"score", d["decision_margin"]}});
      }
    }
    return results;
  }
  static ScratchDir* dir_;
};
ScratchDir* DatasetEvalCli::dir_ = nullptr;

// COCO's keypoint AP (COCOeval, area "all", maxDets 20) by its definition, for the cases built
// here: every image has at most one ground truth, each labelled (num_keypoints > 0, not crowd), and
// at most one detection, so a detection is a true positive at OKS threshold t when its OKS with its
// image's ground truth is >= t (none: a false positive). Per threshold t = .50, .55, ..., .95: the
// detections by descending score, recall TP/gts and precision TP/(TP+FP) after each, the precision
// made non-increasing from the right and read at recall points 0, .01, ..., 1 (the first detection
// whose recall reaches the point; 0 past the last); AP the mean of the 10 x 101 readings.
double ap_by_definition(std::vector<std::pair<double, double>> score_oks, int gts) {
  std::stable_sort(score_oks.begin(), score_oks.end(),
                   [](const auto& a, const auto& b) { return a.first > b.first; });
  double sum = 0.0;
  for (int k = 0; k < 10; ++k) {
    const double t = 0.5 + 0.05 * k;
    std::vector<double> recall, precision;
    int tp = 0, fp = 0;
    for (const auto& [score, oks] : score_oks) {
      (oks >= t ? tp : fp) += 1;
      recall.push_back(double(tp) / gts);
      precision.push_back(double(tp) / (tp + fp));
    }
    for (int i = static_cast<int>(precision.size()) - 2; i >= 0; --i)
      precision[i] = std::max(precision[i], precision[i + 1]);
    for (int j = 0; j <= 100; ++j) {
      const double r = 0.01 * j;
      const auto it = std::lower_bound(recall.begin(), recall.end(), r);
      if (it != recall.end()) sum += precision[static_cast<std::size_t>(it - recall.begin())];
    }
  }
  return sum / 1010.0;
}

// OKS by its formula: the mean over the ground truth's labelled keypoints (v > 0) of
// exp(-d^2 / (2 area (2 sigma)^2)) (COCOeval's eps of 2^-52 added to the area is below rounding).
double oks_by_definition(const Json& gt, const std::vector<double>& dt, const Json& sigmas) {
  const Json& kp = gt.at("keypoints");
  const double area = gt.at("area").get<double>();
  double sum = 0.0;
  int n = 0;
  for (std::size_t k = 0; k < sigmas.size(); ++k) {
    if (kp[3 * k + 2].get<double>() <= 0) continue;
    const double dx = dt[3 * k] - kp[3 * k].get<double>(),
                 dy = dt[3 * k + 1] - kp[3 * k + 1].get<double>();
    const double s2 = std::pow(2.0 * sigmas[k].get<double>(), 2);
    sum += std::exp(-(dx * dx + dy * dy) / (2.0 * area * s2));
    ++n;
  }
  return sum / n;
}

// The evaluation's CSV without its three corner columns, line by line.
std::string without_corner_columns(const std::string& csv) {
  std::istringstream in(csv);
  std::string line, out;
  while (std::getline(in, line)) {
    for (int k = 0; k < 3; ++k) line.erase(line.rfind(','));
    out += line + "\n";
  }
  return out;
}

TEST_F(DatasetEvalCli, TheBuiltInDetectorReproducesTheSummary) {
  const ScratchDir out("dataset-eval-builtin");
  const Json doc = eval("", out / "e");
  EXPECT_EQ(without_corner_columns(read_text(out / "e/evaluation.csv")),
            read_text(ds() / "summary.csv"));
  const Json summary = Json::parse(read_text(ds() / "summary.json"));
  EXPECT_EQ(doc.at("detection_rate"), summary.at("detection_rate"));
  EXPECT_EQ(doc.at("images_with_tag"), summary.at("images_with_tag"));
  // The built-in detector's AP against the definition, from the detections and the ground truth.
  const Json coco = Json::parse(read_text(ds() / "annotations.json"));
  const Json& sigmas = coco.at("info").at("kpt_oks_sigmas");
  std::map<long, const Json*> gt_of;
  int gts = 0;
  for (const Json& a : coco.at("annotations")) {
    ASSERT_GT(a.at("num_keypoints").get<int>(), 0) << a.dump();  // the definition's case
    ASSERT_EQ(a.at("iscrowd"), 0);
    ASSERT_TRUE(gt_of.emplace(a.at("image_id").get<long>(), &a).second) << "one tag per image";
    ++gts;
  }
  std::vector<std::pair<double, double>> score_oks;
  for (const Json& r : native_results()) {
    const auto it = gt_of.find(r.at("image_id").get<long>());
    score_oks.emplace_back(
        r.at("score").get<double>(),
        it == gt_of.end()
            ? 0.0
            : oks_by_definition(*it->second, r.at("keypoints").get<std::vector<double>>(), sigmas));
  }
  ASSERT_FALSE(score_oks.empty());
  // The same sums in another order: a few roundings.
  EXPECT_NEAR(doc.at("keypoints").at("AP").get<double>(), ap_by_definition(score_oks, gts), 1e-12);
  EXPECT_EQ(doc.at("kpt_oks_sigmas"),
            Json::parse(read_text(ds() / "annotations.json")).at("info").at("kpt_oks_sigmas"));

  // The same detections from a file: the same numbers.
  const fs::path results = out.write("results.json", native_results().dump());
  const Json from_file = eval("--detections " + q(results), out / "f");
  EXPECT_EQ(read_text(out / "f/evaluation.csv"), read_text(out / "e/evaluation.csv"));
  EXPECT_EQ(from_file.at("keypoints"), doc.at("keypoints"));
}

// Every annotation's segmentation, read by COCO's rule (support_coco_raster, a port of
// pycocotools' annToMask), is its image's visible mask PNG pixel for pixel; area is that mask's
// pixel count and bbox its pixels' box in pixel edges.
TEST_F(DatasetEvalCli, SegmentationsRasteriseToTheVisibleMasks) {
  const Json coco = Json::parse(read_text(ds() / "annotations.json"));
  std::map<long, Json> images;
  for (const Json& im : coco.at("images")) images[im.at("id").get<long>()] = im;
  int checked = 0;
  for (const Json& a : coco.at("annotations")) {
    const Json& im = images.at(a.at("image_id").get<long>());
    const fs::path sample = ds() / fs::path(im.at("file_name").get<std::string>()).parent_path();
    const Json labels = Json::parse(read_text(sample / "labels.json"));
    Json cam;
    for (const Json& c : labels.at("cameras"))
      if (c.at("name") == im.at("camera")) cam = c;
    const cv::Mat mask = cv::imread(
        (sample / cam.at("mask_visib_image").get<std::string>()).string(), cv::IMREAD_UNCHANGED);
    ASSERT_EQ(mask.type(), CV_8U);
    const int w = im.at("width"), h = im.at("height");
    ASSERT_EQ(mask.cols, w);
    ASSERT_EQ(mask.rows, h);
    const std::vector<std::uint8_t> got = coco_ann_to_mask(a.at("segmentation"), h, w);
    long wrong = 0, count = 0;
    int x0 = w, y0 = h, x1 = -1, y1 = -1;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const bool on = mask.at<std::uint8_t>(y, x) != 0;
        wrong += got[static_cast<std::size_t>(y) * w + x] != (on ? 1 : 0);
        if (!on) continue;
        ++count;
        x0 = std::min(x0, x), y0 = std::min(y0, y), x1 = std::max(x1, x), y1 = std::max(y1, y);
      }
    EXPECT_EQ(wrong, 0) << im.at("file_name");
    EXPECT_EQ(a.at("area").get<long>(), count) << im.at("file_name");
    EXPECT_EQ(a.at("bbox"), Json({x0, y0, x1 - x0 + 1, y1 - y0 + 1})) << im.at("file_name");
    ++checked;
  }
  EXPECT_GE(checked, 5);
}

// The built-in run writes its detections as COCO keypoint results: the labels' own detections
// (the detector that made them, on the same images), score the decision margin; given back with
// --detections they score the same numbers, bin by bin and AP by AP, and a run on a user's file
// writes no detections of its own.
TEST_F(DatasetEvalCli, TheBuiltInDetectionsFileReadBackScoresTheSame) {
  const ScratchDir out("dataset-eval-own");
  const Json builtin = eval("", out / "e");
  ASSERT_TRUE(fs::is_regular_file(out / "e/detections.json"));
  const Json written = Json::parse(read_text(out / "e/detections.json"));
  EXPECT_EQ(written, native_results());
  ASSERT_FALSE(written.empty());
  const Json from_file = eval("--detections " + q(out / "e/detections.json"), out / "f");
  EXPECT_EQ(read_text(out / "f/evaluation.csv"), read_text(out / "e/evaluation.csv"));
  EXPECT_EQ(from_file.at("keypoints"), builtin.at("keypoints"));
  EXPECT_EQ(from_file.at("detection_rate"), builtin.at("detection_rate"));
  EXPECT_EQ(from_file.at("by_visib_fract"), builtin.at("by_visib_fract"));
  EXPECT_FALSE(fs::exists(out / "f/detections.json"));
}

TEST_F(DatasetEvalCli, GroundTruthKeypointsAsDetectionsScoreOne) {
  const ScratchDir out("dataset-eval-truth");
  const Json coco = Json::parse(read_text(ds() / "annotations.json"));
  Json results = Json::array();
  for (const Json& a : coco.at("annotations"))
    results.push_back({{"image_id", a["image_id"]},
                       {"category_id", 1},
                       {"keypoints", a["keypoints"]},
                       {"score", 1.0}});
  const Json doc = eval("--detections " + q(out.write("truth.json", results.dump())), out / "e");
  EXPECT_EQ(doc.at("keypoints").at("AP").get<double>(), 1.0);
  EXPECT_EQ(doc.at("keypoints").at("AR").get<double>(), 1.0);
}

// A constructed case on the dataset's own ground truth: detections moved off the truth so that
// their OKS is chosen (each keypoint k moved along x by d_k with exp(-d_k^2 / (2 area (2 s_k)^2))
// = the chosen OKS), scored so that precision has to be interpolated (the worst placed first), and
// the remaining tags missed; AP and AR against the definition.
TEST_F(DatasetEvalCli, ApIsCocoApOnAConstructedCase) {
  const ScratchDir out("dataset-eval-constructed");
  const Json coco = Json::parse(read_text(ds() / "annotations.json"));
  const Json& sigmas = coco.at("info").at("kpt_oks_sigmas");
  const Json& annotations = coco.at("annotations");
  ASSERT_GE(annotations.size(), 6u);
  for (const Json& a : annotations) ASSERT_GT(a.at("num_keypoints").get<int>(), 0);
  // OKS chosen away from the thresholds (.50 .. .95), and the scores.
  const std::vector<double> oks{0.62, 1.0, 0.40, 0.97, 0.83};
  const std::vector<double> score{0.9, 0.8, 0.7, 0.6, 0.5};
  Json results = Json::array();
  std::vector<std::pair<double, double>> score_oks;
  for (std::size_t i = 0; i < oks.size(); ++i) {
    const Json& a = annotations[i];
    std::vector<double> kp = a.at("keypoints").get<std::vector<double>>();
    for (std::size_t k = 0; k < sigmas.size(); ++k) {
      const double s2 = std::pow(2.0 * sigmas[k].get<double>(), 2);
      kp[3 * k] += std::sqrt(-std::log(oks[i]) * 2.0 * a.at("area").get<double>() * s2);
      kp[3 * k + 2] = 2;
    }
    ASSERT_NEAR(oks_by_definition(a, kp, sigmas), oks[i], 1e-12);
    results.push_back(
        {{"image_id", a["image_id"]}, {"category_id", 1}, {"keypoints", kp}, {"score", score[i]}});
    score_oks.emplace_back(score[i], oks[i]);
  }
  const int gts = static_cast<int>(annotations.size());
  const Json doc =
      eval("--detections " + q(out.write("constructed.json", results.dump())), out / "e");
  const double ap = ap_by_definition(score_oks, gts);
  EXPECT_NEAR(doc.at("keypoints").at("AP").get<double>(), ap, 1e-12);
  // AR: per threshold the share of the tags found, averaged (OKS >= t: 4 of the 5 at .50-.60,
  // 3 at .65-.80, 2 at .85-.95).
  EXPECT_NEAR(doc.at("keypoints").at("AR").get<double>(), (3 * 4 + 4 * 3 + 3 * 2) / (10.0 * gts),
              1e-12);
  std::printf("constructed case: %d tags, AP %.6f\n", gts, ap);
}

TEST_F(DatasetEvalCli, ABadDetectionsFileIsRefusedNamingIt) {
  const ScratchDir dir("dataset-eval-bad");
  const std::string kp = "[1,2,2,3,4,2,5,6,2,7,8,2,9,10,2]";
  const std::vector<std::pair<std::string, std::string>> cases{
      {"[{\"image_id\": 1, \"category_id\": 1, \"keypoints\": " + kp + ", \"score\": 1",
       "not valid JSON"},
      {"{}", "expected a JSON array"},
      {"[{\"image_id\": 1, \"category_id\": 1, \"keypoints\": " + kp +
           ", \"score\": 1, \"score\": 2}]",
       "'score' given twice"},
      {"[{\"image_id\": 1, \"category_id\": 1, \"keypoints\": [1, 2, 2], \"score\": 1}]",
       "'keypoints': expected 15 numbers"},
      {"[{\"image_id\": 999999, \"category_id\": 1, \"keypoints\": " + kp + ", \"score\": 1}]",
       "'image_id'"},
      {"[{\"image_id\": 1, \"category_id\": 2, \"keypoints\": " + kp + ", \"score\": 1}]",
       "'category_id'"},
      {"[{\"image_id\": 1, \"category_id\": 1, \"keypoints\": " + kp + ", \"score\": \"high\"}]",
       "'score': expected a finite number"},
      {"[{\"image_id\": 1, \"category_id\": 1, \"keypoints\": " + kp + "}]", "'score' is missing"},
  };
  int n = 0;
  for (const auto& [text, message] : cases) {
    const fs::path file = dir.write("bad" + std::to_string(n++) + ".json", text);
    const auto r =
        run_cli("dataset-eval " + q(ds()) + " --detections " + q(file) + " -o " + q(dir / "out"));
    EXPECT_EQ(r.exit_code, 2) << text;
    EXPECT_NE(r.err.find(file.string()), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir / "out")) << text;
  }
  const auto missing = run_cli("dataset-eval " + q(ds()) + " --detections " + q(dir / "none.json"));
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find((dir / "none.json").string()), std::string::npos) << missing.err;
}

TEST_F(DatasetEvalCli, AnUnknownFormatIsRefusedBeforeAnythingIsWritten) {
  const ScratchDir dir("dataset-format");
  const auto r = run_cli("dataset " + q(ds() / "../eval.yaml") + " -o " + q(dir / "out") +
                         " --format native,pdf");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("unknown format 'pdf'"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "out"));
}

TEST_F(DatasetEvalCli, OnlyTheFormatsAskedForAreWritten) {
  const ScratchDir dir("dataset-format-coco");
  const auto r = run_cli("dataset-merge " + q(ds()) + " -o " + q(dir / "out") +
                         " --figures none --format coco");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::is_regular_file(dir / "out/annotations.json"));
  EXPECT_EQ(read_text(dir / "out/annotations.json"), read_text(ds() / "annotations.json"));
  EXPECT_FALSE(fs::exists(dir / "out/bop"));
  EXPECT_FALSE(fs::exists(dir / "out/labels.csv"));
  EXPECT_TRUE(fs::is_regular_file(dir / "out/summary.csv"));
}

// On colour images dataset-eval must see the grey the samples' detector saw (sim::luma), so the
// built-in detector reproduces the summary of an RGB dataset too, and its BOP images are rgb/.
TEST(DatasetEvalRgb, TheBuiltInDetectorReproducesTheSummaryOfAColourDataset) {
  const ScratchDir dir("dataset-eval-rgb");
  const fs::path spec = dir.write(
      "rgb.yaml", "name: rgb\nseed: 11\nsamples: 3\nscene: " + std::string(SM7_SOURCE_DIR) +
                      "/scenes/paper/no_obstacle.yaml\n"
                      "poses: {mode: joint_limits, theta1_deg: [-20, 60], theta2_deg: [-120, 0], "
                      "d3_mm: [0, 150]}\n"
                      "appearance: {color: rgb, key_light: {azimuth_deg: [-90, 90], elevation_deg: "
                      "[25, 75], diffuse: [0.1, 0.6]}}\n");
  const auto made = run_cli("dataset " + q(spec) + " -o " + q(dir / "ds") + " --figures none");
  ASSERT_EQ(made.exit_code, 0) << made.err;
  const auto r = run_cli("dataset-eval " + q(dir / "ds") + " -o " + q(dir / "e"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(without_corner_columns(read_text(dir / "e/evaluation.csv")),
            read_text(dir / "ds/summary.csv"));
  EXPECT_TRUE(fs::is_directory(dir / "ds/bop/train/000000/rgb"));
  EXPECT_FALSE(fs::exists(dir / "ds/bop/train/000000/gray"));
}

}  // namespace
}  // namespace sm7::app
