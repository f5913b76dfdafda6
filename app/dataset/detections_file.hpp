#pragma once
// A detector's output in COCO's keypoint results format, read strictly: a JSON array of objects
// {"image_id" (an image of the dataset's annotations.json), "category_id" (1, the tag),
// "keypoints" (15 finite numbers: x, y, v of P and the four corners, in the keypoint convention of
// app/dataset/coco.hpp), "score" (finite), and optionally "bbox" ([x, y, w, h], finite, w, h >= 0;
// all results or none, as COCO's loadRes reads the first one to decide)}. Other keys are allowed
// (COCO's own results carry some). Anything else, a duplicated key included, is a UserError naming
// the file, the result and the key.
#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "app/dataset/keypoint_eval.hpp"

namespace sm7::app {

std::vector<KeypointDt> read_detections_file(const std::filesystem::path& path,
                                             const std::set<long>& image_ids);

// The file's text for `dts` (the tag's category; doubles written so that they read back exactly):
// what read_detections_file reads back to the same detections.
std::string detections_file_text(const std::vector<KeypointDt>& dts);

}  // namespace sm7::app
