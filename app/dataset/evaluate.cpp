#include "app/dataset/evaluate.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <set>

#include "app/dataset/coco.hpp"
#include "app/dataset/detections_file.hpp"
#include "app/dataset/files.hpp"
#include "app/dataset/keypoint_eval.hpp"
#include "app/dataset/sample.hpp"
#include "app/dataset/visib_bins.hpp"
#include "app/infra/errors.hpp"
#include "app/infra/format.hpp"
#include "app/infra/provenance.hpp"
#include "app/infra/staged_output.hpp"
#include "core/gray_image.hpp"
#include "sim/renderer.hpp"
#include "sim/scene_spec.hpp"

namespace sm7::app {
namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

namespace {

constexpr const char* kEvalCommand = "dataset-eval";

GrayImage read_gray(const fs::path& path) {
  const cv::Mat m = read_png(path);
  if (m.empty() || m.depth() != CV_8U || (m.channels() != 1 && m.channels() != 3))
    throw UserError(path.string() + ": expected an 8-bit grey or RGB PNG image");
  GrayImage g(m.cols, m.rows);
  for (int y = 0; y < m.rows; ++y)
    for (int x = 0; x < m.cols; ++x) {
      if (m.channels() == 1) {
        g.at(x, y) = m.at<std::uint8_t>(y, x);
      } else {  // the grey the samples' detector saw: sim::luma, not OpenCV's own weights
        const cv::Vec3b& bgr = m.at<cv::Vec3b>(y, x);
        g.at(x, y) = sim::luma(bgr[2], bgr[1], bgr[0]);
      }
    }
  return g;
}

// The built-in detector on every image: P = the detected centre, then the corners (v = 2), score
// the decision margin.
std::vector<KeypointDt> builtin_detections(const fs::path& dir, const std::vector<Json>& labels) {
  vision::TagDetector detector = make_dataset_detector();
  std::vector<KeypointDt> dts;
  for (const Json& L : labels) {
    const int index = L.at("index").get<int>();
    const Json& cams = L.at("cameras");
    for (std::size_t c = 0; c < cams.size(); ++c) {
      const GrayImage image =
          read_gray(dir / sample_dir_name(index) / cams[c].at("image").get<std::string>());
      const auto found = vision::unique_detection(detector.detect(image), sim::kToolTagId);
      if (!found) continue;
      KeypointDt d;
      d.image_id = coco_image_id(index, static_cast<int>(c), static_cast<int>(cams.size()));
      d.keypoints = {found->centre.x(), found->centre.y(), 2};
      for (const auto& corner : found->corners)
        d.keypoints.insert(d.keypoints.end(), {corner.x(), corner.y(), 2});
      d.score = found->decision_margin;
      dts.push_back(std::move(d));
    }
  }
  return dts;
}

std::vector<KeypointGt> keypoint_gts(const Json& coco) {
  std::vector<KeypointGt> gts;
  for (const Json& a : coco.at("annotations")) {
    KeypointGt g;
    g.id = a.at("id");
    g.image_id = a.at("image_id");
    g.keypoints = a.at("keypoints").get<std::vector<double>>();
    g.area = a.at("area").get<double>();
    const auto b = a.at("bbox").get<std::vector<double>>();
    g.bbox = {b[0], b[1], b[2], b[3]};
    g.iscrowd = a.at("iscrowd").get<int>() != 0;
    g.num_keypoints = a.at("num_keypoints");
    gts.push_back(std::move(g));
  }
  return gts;
}

double distance(const KeypointDt& d, int k, const Json& pixel) {
  return std::hypot(d.keypoints[3 * k] - pixel[0].get<double>(),
                    d.keypoints[3 * k + 1] - pixel[1].get<double>());
}

}  // namespace

int run_dataset_eval(const std::string& dir_text, const EvalOptions& options) {
  const fs::path dir(dir_text);
  if (!options.out_dir.empty())
    claim_output_dir(options.out_dir, kEvalCommand, options.force, {dir, options.detections});
  const Json dataset = read_dataset_file(dir);
  std::vector<Json> labels;
  for (int i : scan_samples(dir, false)) labels.push_back(read_sample_labels(dir, i));
  if (labels.empty()) throw UserError(dir.string() + ": the dataset has no complete sample");
  const Json coco = coco_annotations(labels, dataset, dir);
  std::set<long> image_ids;
  for (const Json& im : coco.at("images")) image_ids.insert(im.at("id").get<long>());
  const std::vector<KeypointDt> dts = options.detections.empty()
                                          ? builtin_detections(dir, labels)
                                          : read_detections_file(options.detections, image_ids);

  // The best-scored detection of each image (COCO's order: the first of equal scores).
  std::map<long, const KeypointDt*> best;
  for (const KeypointDt& d : dts) {
    auto [it, fresh] = best.emplace(d.image_id, &d);
    if (!fresh && d.score > it->second->score) it->second = &d;
  }
  std::vector<ImageOutcome> outcomes;
  int with_tag = 0, detected = 0;
  for (const Json& L : labels) {
    const Json& cams = L.at("cameras");
    for (std::size_t c = 0; c < cams.size(); ++c) {
      const Json& cam = cams[c];
      if (cam.at("visib_fract").is_null()) continue;  // the tag is not rendered
      ++with_tag;
      ImageOutcome o;
      o.visib_fract = cam["visib_fract"].get<double>();
      const long id = coco_image_id(L.at("index").get<int>(), static_cast<int>(c),
                                    static_cast<int>(cams.size()));
      if (const auto it = best.find(id); it != best.end()) {
        o.detected = true, ++detected;
        const Json& P = cam.at("P").at("pixel_px");
        if (!P.is_null()) o.centre_error_px = distance(*it->second, 0, P);
        double worst = 0.0;
        for (int k = 0; k < 4; ++k) {
          const Json& px = cam.at("tag_corners").at(k).at("pixel_px");
          if (!px.is_null()) worst = std::max(worst, distance(*it->second, k + 1, px));
        }
        o.corner_error_max_px = worst;
      }
      outcomes.push_back(o);
    }
  }
  const std::vector<VisibBin> bins = visib_bins(outcomes);
  const std::vector<double> sigmas(kTagKeypointSigmas.begin(), kTagKeypointSigmas.end());
  const KeypointStats stats = evaluate_keypoints(
      keypoint_gts(coco), dts, std::vector<long>(image_ids.begin(), image_ids.end()), sigmas);

  const std::string source =
      options.detections.empty() ? "the built-in detector" : options.detections;
  Json keypoints = Json::object();
  for (std::size_t i = 0; i < stats.stats.size(); ++i)
    keypoints[kKeypointStatNames[i]] = stats.stats[i];
  Json doc;
  doc["dataset"] = dataset.value("name", "");
  doc["spec_identity"] = dataset.value("spec_identity", "");
  doc["detections"] = source;
  doc["samples"] = labels.size();
  doc["images_with_tag"] = with_tag;
  doc["detection_rate"] = with_tag ? Json(double(detected) / with_tag) : Json(nullptr);
  doc["by_visib_fract"] = visib_bins_json(bins, true);
  doc["kpt_oks_sigmas"] = sigmas;
  doc["keypoints"] = keypoints;

  std::cout << "dataset-eval " << dir.string() << ": "
            << counted(static_cast<long long>(dts.size()), "detection") << " from " << source
            << ", " << counted(with_tag, "image") << " with the tag\n"
            << visib_bins_table(bins, true);
  std::printf("keypoints (COCO OKS, sigmas %.3f, maxDets 20):", sigmas.front());
  for (std::size_t i = 0; i < stats.stats.size(); ++i)
    std::printf(" %s %.3f", kKeypointStatNames[i], stats.stats[i]);
  std::printf("\n");
  std::fflush(stdout);
  if (!options.out_dir.empty()) {
    StagedOutput out(options.out_dir, kEvalCommand);
    out.write_text("evaluation.json", doc.dump(2) + "\n");
    out.write_text("evaluation.csv", visib_bins_csv(bins, true));
    if (options.detections.empty()) out.write_text(kDetectionsFile, detections_file_text(dts));
    stage_provenance(
        out, {{"inputs",
               Json::array({{{"folder", dir.string()}, {"provenance", read_provenance(dir)}}})}});
    out.commit();
    std::cout << "files: " << (fs::path(options.out_dir) / "evaluation.json").string()
              << ", evaluation.csv"
              << (options.detections.empty() ? std::string(", ") + kDetectionsFile : "") << "\n";
  }
  return 0;
}

}  // namespace sm7::app
