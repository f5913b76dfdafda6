// coco_segmentation (app/dataset/masks.hpp) read back by COCO's own rule (support_coco_raster, a
// port of pycocotools' annToMask): on thin lines, pixels touching only at corners, regions on the
// image's border, holes and islands in holes, and random blobs and noise, the mask COCO makes of
// the segmentation is the mask, pixel for pixel. Polygons are written exactly when the mask has no
// hole (checked by a flood fill of the background from outside the image, through corners too),
// one per region joined through pixel sides (OpenCV's 4-connected components), with integer
// vertices inside the image and at least four of them.
#include <gtest/gtest.h>

#include <random>
#include <string>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "app/dataset/masks.hpp"
#include "support_coco_raster.hpp"

namespace sm7::app {
namespace {

using testing::coco_ann_to_mask;

// Whether some background pixel cannot be reached from outside the image through background
// pixels' sides or corners.
bool has_hole(const cv::Mat& mask) {
  const int w = mask.cols + 2, h = mask.rows + 2;
  std::vector<char> seen(static_cast<std::size_t>(w) * h, 0);
  const auto bg = [&](int x, int y) {  // padded coordinates
    return x == 0 || y == 0 || x == w - 1 || y == h - 1 || !mask.at<std::uint8_t>(y - 1, x - 1);
  };
  std::vector<std::pair<int, int>> stack{{0, 0}};
  seen[0] = 1;
  while (!stack.empty()) {
    const auto [x, y] = stack.back();
    stack.pop_back();
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const int nx = x + dx, ny = y + dy;
        if (nx < 0 || ny < 0 || nx >= w || ny >= h || seen[ny * w + nx] || !bg(nx, ny)) continue;
        seen[ny * w + nx] = 1;
        stack.emplace_back(nx, ny);
      }
  }
  for (int y = 1; y < h - 1; ++y)
    for (int x = 1; x < w - 1; ++x)
      if (bg(x, y) && !seen[y * w + x]) return true;
  return false;
}

struct Counts {
  int polygons = 0, rle = 0;
};

void expect_exact(const cv::Mat& mask, const std::string& what, Counts& counts) {
  const Json seg = coco_segmentation(mask);
  const std::vector<std::uint8_t> got = coco_ann_to_mask(seg, mask.rows, mask.cols);
  int wrong = 0;
  for (int y = 0; y < mask.rows; ++y)
    for (int x = 0; x < mask.cols; ++x)
      wrong +=
          got[static_cast<std::size_t>(y) * mask.cols + x] != (mask.at<std::uint8_t>(y, x) ? 1 : 0);
  EXPECT_EQ(wrong, 0) << what << ": " << seg.dump().substr(0, 300);
  if (has_hole(mask)) {
    EXPECT_TRUE(seg.is_object()) << what << ": a mask with a hole is RLE";
    ++counts.rle;
    return;
  }
  ASSERT_TRUE(seg.is_array()) << what << ": a mask without a hole is polygons";
  ++counts.polygons;
  cv::Mat labels;
  const int regions = cv::connectedComponents(mask, labels, 4) - 1;
  EXPECT_EQ(static_cast<int>(seg.size()), regions) << what;
  for (const Json& p : seg) {
    EXPECT_GE(p.size(), 8u) << what;
    EXPECT_EQ(p.size() % 2, 0u) << what;
    for (std::size_t i = 0; i < p.size(); ++i) {
      ASSERT_TRUE(p[i].is_number_integer()) << what;
      EXPECT_GE(p[i].get<int>(), 0) << what;
      EXPECT_LE(p[i].get<int>(), i % 2 ? mask.rows : mask.cols) << what;
    }
  }
}

cv::Mat from_rows(const std::vector<std::string>& rows) {
  cv::Mat m =
      cv::Mat::zeros(static_cast<int>(rows.size()), static_cast<int>(rows[0].size()), CV_8U);
  for (int y = 0; y < m.rows; ++y)
    for (int x = 0; x < m.cols; ++x) m.at<std::uint8_t>(y, x) = rows[y][x] == '#' ? 255 : 0;
  return m;
}

TEST(CocoSegmentation, DrawnCasesRasteriseToTheMask) {
  Counts n;
  const std::vector<std::vector<std::string>> cases{
      {"#"},
      {"...", ".#.", "..."},
      {"#..", "...", "..#"},                          // corner pixels of the image
      {"####", "####"},                               // the whole image
      {"......", ".####.", "......"},                 // a 1 px line
      {".#.", ".#.", ".#.", ".#."},                   // a vertical one, on both borders
      {"#....", ".#...", "..#..", "...#.", "....#"},  // a diagonal: corners only
      {"#.#.", ".#.#", "#.#.", ".#.#"},               // a checkerboard
      {"###", "#.#", "##."},                          // enclosed but for a corner: no hole
      {".....", ".###.", ".#.#.", ".###.", "....."},  // a hole
      {"#####", "#...#", "#.#.#", "#...#", "#####"},  // an island in a hole
      {"##.##", "#...#", ".....", "#...#", "##.##"},  // four corners' regions
      {"..#..", ".#.#.", "#...#", ".#.#.", "..#.."},  // a diamond of corner contacts
      {"###.", "#.#.", "####", "..##"},               // a hole beside a notch
  };
  for (std::size_t i = 0; i < cases.size(); ++i)
    expect_exact(from_rows(cases[i]), "case " + std::to_string(i), n);
  EXPECT_EQ(n.rle, 3);  // the ring, the island and the notched ring; the rest are polygons
}

// Random blobs (ellipses and rotated rectangles, some cut by the image's border, some overlapping
// or cut out of each other) and random noise of several densities, on images of 1 to 48 px a side.
TEST(CocoSegmentation, RandomMasksRasteriseToTheMask) {
  std::mt19937 rng(24);
  std::uniform_int_distribution<int> side(1, 48);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Counts n;
  for (int trial = 0; trial < 400; ++trial) {
    const int w = side(rng), h = side(rng);
    cv::Mat m = cv::Mat::zeros(h, w, CV_8U);
    if (trial % 2 == 0) {
      const int shapes = 1 + trial % 5;
      for (int s = 0; s < shapes; ++s) {
        const cv::Point2f c(float(unit(rng) * w), float(unit(rng) * h));
        const cv::Size2f size(float(0.5 + unit(rng) * w), float(0.5 + unit(rng) * h));
        const double angle = unit(rng) * 180;
        const int colour = s > 0 && unit(rng) < 0.3 ? 0 : 255;  // some cut out
        if (unit(rng) < 0.5) {
          cv::ellipse(m, cv::RotatedRect(c, size, float(angle)), cv::Scalar(colour), cv::FILLED);
        } else {
          cv::Point2f p[4];
          cv::RotatedRect(c, size, float(angle)).points(p);
          std::vector<cv::Point> q(p, p + 4);
          cv::fillConvexPoly(m, q, cv::Scalar(colour));
        }
      }
    } else {
      const double density = 0.1 + 0.8 * unit(rng);
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) m.at<std::uint8_t>(y, x) = unit(rng) < density ? 255 : 0;
    }
    if (cv::countNonZero(m) == 0) continue;
    expect_exact(m, "trial " + std::to_string(trial), n);
  }
  // both forms exercised, polygons on most blobs
  EXPECT_GT(n.polygons, 150);
  EXPECT_GT(n.rle, 50);
  std::printf("random masks: %d as polygons, %d as RLE\n", n.polygons, n.rle);
}

}  // namespace
}  // namespace sm7::app
