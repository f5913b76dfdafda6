#pragma once
// The dataset-level files, made from every complete sample's labels (ascending index), so that they
// depend only on the set of samples, not on the shard or the worker that made each:
//   annotations.json  COCO keypoints (app/dataset/coco.hpp), format coco
//   bop/              the BOP scene-wise folder (app/dataset/bop.hpp), format bop
//   labels.csv        one row per image, format native
//   summary.csv       detection rate and centre error per visible-fraction bin
//   summary.json      the same, plus the achieved share of occluded samples and the hidden images'
//                     bins split by what hides the tag (an obstacle, or only the robot's tool)
//   summary_data.csv  the summary figure's data: per bin images, detections, centre errors
// (the figure itself, summary.png, is drawn from it by the command: app/report/figures.hpp)
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "app/dataset/formats.hpp"

namespace sm7::app {

// The files above and the summary figure's drawings, by name (for --force, which removes them).
// The files of a format not asked for are removed, so a folder holds only what its last run wrote.
const std::vector<std::string>& dataset_report_files();

struct DatasetSummary {
  int samples = 0, images = 0, images_with_tag = 0;
  int occluded_samples = 0;  // some camera's visible fraction < 1
  int obstacle_samples = 0;  // of those, some camera's tag partly hidden by an obstacle
  double detection_rate = 0.0;
  std::string table;  // a text table for the terminal
};

DatasetSummary write_dataset_reports(const std::filesystem::path& dir,
                                     const std::vector<nlohmann::ordered_json>& labels,
                                     const nlohmann::ordered_json& dataset,
                                     const DatasetFormats& formats);

}  // namespace sm7::app
