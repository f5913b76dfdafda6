// COCO's keypoint evaluation as the project computes it, against hand computations on small cases
// built so that each step of COCOeval shows: OKS from its formula, greedy matching by score, a
// duplicate detection as a false positive, a detection good enough for the low OKS thresholds only,
// 101-point interpolated precision, and the area ranges (unmatched detections outside the range
// ignored; a range with no ground truth gives -1).
#include <gtest/gtest.h>

#include <cmath>

#include "app/dataset/keypoint_eval.hpp"

namespace sm7::app {
namespace {

const std::vector<double> kSigmas{0.1, 0.1};  // (2 sigma)^2 = 0.04

KeypointGt gt(long image, double area) {
  KeypointGt g;
  g.id = image, g.image_id = image;
  g.keypoints = {10, 10, 2, 20, 10, 2};
  g.area = area;
  g.bbox = {10, 10, 10, 1};
  g.num_keypoints = 2;
  return g;
}
KeypointDt dt(long image, double score, double dx) {
  KeypointDt d;
  d.image_id = image, d.score = score;
  d.keypoints = {10 + dx, 10, 2, 20, 10, 2};  // the first keypoint dx px off
  return d;
}

TEST(KeypointEval, OksIsTheMeanOfTheLabelledKeypointsGaussians) {
  // d = 1 px, area 100: exp(-1 / (2 * 100 * 0.04)) for the first keypoint, 1 for the second.
  EXPECT_NEAR(keypoint_oks(gt(1, 100), dt(1, 1, 1).keypoints, kSigmas),
              (std::exp(-1.0 / 8.0) + 1.0) / 2.0, 1e-15);
  // A hidden-but-labelled keypoint (v = 1) counts; an unlabelled one (v = 0) does not.
  KeypointGt g = gt(1, 100);
  g.keypoints[5] = 0;  // the second keypoint unlabelled
  EXPECT_NEAR(keypoint_oks(g, dt(1, 1, 1).keypoints, kSigmas), std::exp(-1.0 / 8.0), 1e-15);
  g.keypoints[5] = 1;
  EXPECT_NEAR(keypoint_oks(g, dt(1, 1, 1).keypoints, kSigmas), (std::exp(-1.0 / 8.0) + 1.0) / 2.0,
              1e-15);
  // No labelled keypoint: the distance outside the box enlarged by its size each way
  // (x in [0, 30], y in [9, 12]); inside it scores 1.
  g.keypoints[2] = g.keypoints[5] = 0;
  EXPECT_EQ(keypoint_oks(g, {25, 11, 0, 5, 10, 0}, kSigmas), 1.0);
  EXPECT_NEAR(keypoint_oks(g, {32, 11, 0, 5, 10, 0}, kSigmas),
              (std::exp(-4.0 / 0.04 / 100.0 / 2.0) + 1.0) / 2.0, 1e-15);
}

TEST(KeypointEval, ApAndArByHandOverThresholdsAndRecallPoints) {
  // Three images, one tag each (area 100). A: an exact detection (score .9) and an exact
  // duplicate (.7); B: 2 px off (.8), OKS (exp(-4/8) + 1)/2 = 0.803, above the thresholds .50 to
  // .80 and below .85 to .95; C: missed.
  const std::vector<KeypointGt> gts{gt(1, 100), gt(2, 100), gt(3, 100)};
  const std::vector<KeypointDt> dts{dt(1, 0.9, 0), dt(2, 0.8, 2), dt(1, 0.7, 0)};
  ASSERT_NEAR(keypoint_oks(gts[1], dts[1].keypoints, kSigmas), 0.8032653298563167, 1e-12);
  const KeypointStats s = evaluate_keypoints(gts, dts, {1, 2, 3}, kSigmas);
  // Thresholds .50-.80 (7): TP, TP, FP -> recall 1/3, 2/3, 2/3, precision 1, 1, 2/3: the recall
  // points 0 .. 0.66 (67 of 101) read precision 1, the rest 0. Thresholds .85-.95 (3): TP, FP, FP
  // -> recall 1/3 throughout: points 0 .. 0.33 (34) read 1.
  EXPECT_NEAR(s.stats[0], (7 * 67 + 3 * 34) / 1010.0, 1e-12);          // AP
  EXPECT_NEAR(s.stats[1], 67 / 101.0, 1e-12);                          // AP .50
  EXPECT_NEAR(s.stats[2], 67 / 101.0, 1e-12);                          // AP .75
  EXPECT_NEAR(s.stats[5], (7 * 2 / 3.0 + 3 * 1 / 3.0) / 10.0, 1e-12);  // AR
  EXPECT_NEAR(s.stats[6], 2 / 3.0, 1e-12);                             // AR .50
  // Area 100 is below the medium range (32^2 .. 96^2): no ground truth there, -1 as COCOeval.
  EXPECT_EQ(s.stats[3], -1.0);
  EXPECT_EQ(s.stats[4], -1.0);
  EXPECT_EQ(s.stats[8], -1.0);
}

TEST(KeypointEval, UnmatchedDetectionsOutsideTheAreaRangeAreIgnored) {
  // Area 2000 (medium). A: exact (.9) and an exact duplicate scored above B's exact one (.85 over
  // .8); C missed. The detections' own area (their keypoints' extent, 10 x 0 px) is outside every
  // range but "all".
  const std::vector<KeypointGt> gts{gt(1, 2000), gt(2, 2000), gt(3, 2000)};
  const std::vector<KeypointDt> dts{dt(1, 0.9, 0), dt(2, 0.8, 0), dt(1, 0.85, 0)};
  const KeypointStats s = evaluate_keypoints(gts, dts, {1, 2, 3}, kSigmas);
  // "all": TP, FP, TP -> recall 1/3, 1/3, 2/3, precision 1, 1/2, 2/3, made monotone 1, 2/3, 2/3:
  // points 0 .. 0.33 read 1 (34), 0.34 .. 0.66 read 2/3 (33).
  EXPECT_NEAR(s.stats[0], (34 + 33 * 2 / 3.0) / 101.0, 1e-12);
  // "medium": the duplicate is unmatched and outside the range, so ignored: TP, TP.
  EXPECT_NEAR(s.stats[3], 67 / 101.0, 1e-12);
  EXPECT_EQ(s.stats[4], -1.0);  // large: no ground truth
  EXPECT_NEAR(s.stats[5], 2 / 3.0, 1e-12);
  EXPECT_NEAR(s.stats[8], 2 / 3.0, 1e-12);
  // With boxes the detections' area is the box's (COCO's loadRes when the first result has one):
  // 50 x 50 = 2500 is medium, so the duplicate counts as a false positive there too.
  std::vector<KeypointDt> boxed = dts;
  for (auto& d : boxed) d.bbox = std::array<double, 4>{0, 0, 50, 50};
  EXPECT_NEAR(evaluate_keypoints(gts, boxed, {1, 2, 3}, kSigmas).stats[3],
              (34 + 33 * 2 / 3.0) / 101.0, 1e-12);
}

}  // namespace
}  // namespace sm7::app
