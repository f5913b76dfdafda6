#pragma once
// COCO's keypoint evaluation, computed by the project as pycocotools' COCOeval(..., 'keypoints')
// computes it (PythonAPI/pycocotools/cocoeval.py and coco.py's loadRes of the COCO API), for one
// category: pycocotools is not a Debian package, and dataset-eval must run with what Debian ships.
//
//   OKS(dt, gt) = mean over gt's labelled keypoints (v > 0) of exp(-d^2 / (2 (area + eps) (2 s)^2)),
//     d the keypoint's pixel distance, area gt's, s the keypoint's sigma, eps = 2^-52; a gt without
//     labelled keypoints scores the distance outside its box enlarged by its size each way.
//   Per image and area range: dts by descending score (stable), at most maxDets = 20; each dt, for
//   each OKS threshold .50:.05:.95, takes the unmatched gt of highest OKS >= the threshold,
//   preferring gts not ignored (iscrowd, num_keypoints = 0, or area outside the range); unmatched dts
//   outside the range are ignored.
//   Over all images: dts by descending score (stable over the images' order), precision made
//   monotone from the right and read at the 101 recall thresholds 0:.01:1 (0 past the last recall);
//   AP the mean over thresholds and recall points, AR the mean over thresholds of the final recall.
//   A dt's area (for the range) is its box's when the first result has a bbox, else the extent of
//   its keypoints (loadRes).
#include <array>
#include <optional>
#include <string>
#include <vector>

namespace sm7::app {

struct KeypointGt {
  long id = 0, image_id = 0;
  std::vector<double> keypoints;  // x, y, v per keypoint
  double area = 0;
  std::array<double, 4> bbox{};  // x, y, w, h
  bool iscrowd = false;
  int num_keypoints = 0;
};

struct KeypointDt {
  long image_id = 0;
  std::vector<double> keypoints;  // x, y, v per keypoint (v unused)
  double score = 0;
  std::optional<std::array<double, 4>> bbox;
};

// COCOeval.stats for keypoints, in its order: AP, AP .50, AP .75, AP medium, AP large, AR, AR .50,
// AR .75, AR medium, AR large; -1 where nothing is there to evaluate (as COCOeval).
struct KeypointStats {
  std::array<double, 10> stats{};
};
inline constexpr std::array<const char*, 10> kKeypointStatNames{
    "AP", "AP50", "AP75", "AP_medium", "AP_large", "AR", "AR50", "AR75", "AR_medium", "AR_large"};

double keypoint_oks(const KeypointGt& gt, const std::vector<double>& dt_keypoints,
                    const std::vector<double>& sigmas);

// image_ids: every image of the ground truth (COCOeval's imgIds: the images sorted by id).
KeypointStats evaluate_keypoints(const std::vector<KeypointGt>& gts,
                                 const std::vector<KeypointDt>& dts, std::vector<long> image_ids,
                                 const std::vector<double>& sigmas);

}  // namespace sm7::app
