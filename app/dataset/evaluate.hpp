#pragma once
// `sm7sim dataset-eval DIR [--detections FILE] [-o OUT]`: a detector's output scored against the
// dataset's labels. Detections are the built-in detector's (make_dataset_detector) run on the
// dataset's images, or a user's file in COCO's keypoint results format (detections_file.hpp).
// Scores: per visible-fraction bin (visib_bins.hpp) the images, detections, detection rate, the
// centre's error and the worst corner's error (px, against the projected truth); and COCO's
// keypoint AP / AR (keypoint_eval.hpp) with the sigmas of annotations.json (coco.hpp). With the
// built-in detector the bins reproduce the dataset's summary.csv. Printed, and with -o written to
// OUT/evaluation.json and OUT/evaluation.csv; with the built-in detector also its detections, as
// COCO's keypoint results file OUT/detections.json (every detection of the tag, image by image:
// P = the detected centre, then the corners, each v = 2; score = the decision margin, the
// detector's own confidence, of which COCO's AP uses only the order), which --detections reads back
// to the same numbers.
#include <string>

namespace sm7::app {

inline constexpr const char* kDetectionsFile = "detections.json";

struct EvalOptions {
  std::string detections;  // empty: the built-in detector
  std::string out_dir;     // empty: print only
  bool force = false;      // replace an -o folder that is not dataset-eval's own
};

int run_dataset_eval(const std::string& dir, const EvalOptions& options);

}  // namespace sm7::app
