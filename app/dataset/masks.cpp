#include "app/dataset/masks.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

#include <opencv2/imgproc.hpp>

namespace sm7::app {
namespace {

std::optional<PixelBox> extent(const cv::Mat& mask) {
  std::optional<PixelBox> box;
  for (int y = 0; y < mask.rows; ++y) {
    for (int x = 0; x < mask.cols; ++x) {
      if (!mask.at<std::uint8_t>(y, x)) continue;
      if (!box) box = PixelBox{x, y, x, y};
      box->x0 = std::min(box->x0, x), box->x1 = std::max(box->x1, x);
      box->y0 = std::min(box->y0, y), box->y1 = std::max(box->y1, y);
    }
  }
  return box;
}

}  // namespace

TagMasks tag_masks(const std::vector<int>& unoccluded, const std::vector<int>& occluded,
                   const std::vector<double>& depth_mm, int tag_geom, int width_px, int height_px) {
  TagMasks t;
  t.mask = cv::Mat::zeros(height_px, width_px, CV_8U);
  t.mask_visib = cv::Mat::zeros(height_px, width_px, CV_8U);
  t.depth = cv::Mat::zeros(height_px, width_px, CV_16U);
  for (int y = 0; y < height_px; ++y) {
    for (int x = 0; x < width_px; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * width_px + x;
      const double units = std::round(depth_mm[i] / kDepthScaleMm);
      if (units > 0 && units <= 65535)
        t.depth.at<std::uint16_t>(y, x) = static_cast<std::uint16_t>(units);
      if (unoccluded[i] != tag_geom) continue;
      t.mask.at<std::uint8_t>(y, x) = 255;
      if (occluded[i] == tag_geom) t.mask_visib.at<std::uint8_t>(y, x) = 255;
      if (t.depth.at<std::uint16_t>(y, x) > 0) ++t.valid;
    }
  }
  t.box = extent(t.mask);
  t.box_visib = extent(t.mask_visib);
  return t;
}

Json mask_polygons(const cv::Mat& mask) {
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(mask.clone(), contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
  Json polygons = Json::array();
  for (const auto& contour : contours) {
    Json p = Json::array();
    if (contour.size() >= 3) {
      for (const cv::Point& v : contour) p.insert(p.end(), {double(v.x), double(v.y)});
    } else {
      const cv::Rect r = cv::boundingRect(contour);  // the pixels r.x .. r.x + r.width - 1
      const double x0 = r.x - 0.5, y0 = r.y - 0.5, x1 = x0 + r.width, y1 = y0 + r.height;
      p = {x0, y0, x1, y0, x1, y1, x0, y1};
    }
    polygons.push_back(p);
  }
  return polygons;
}

namespace {

// The four directions along pixel edges, in image coordinates (y down), clockwise as seen.
constexpr std::array<int, 4> kDx{1, 0, -1, 0}, kDy{0, 1, 0, -1};  // right, down, left, up

bool on(const cv::Mat& mask, int x, int y) {
  return x >= 0 && y >= 0 && x < mask.cols && y < mask.rows && mask.at<std::uint8_t>(y, x);
}

// The boundary's edges, directed so that the region is on their right (each pixel's own sides run
// clockwise: top rightwards, right side down, bottom leftwards, left side up): per pixel corner
// (x, y), index y * (cols + 1) + x, the directions leaving it as bits 1 << d.
std::vector<std::uint8_t> boundary_edges(const cv::Mat& mask) {
  const int w = mask.cols + 1;
  std::vector<std::uint8_t> out(static_cast<std::size_t>(w) * (mask.rows + 1), 0);
  for (int y = 0; y < mask.rows; ++y) {
    for (int x = 0; x < mask.cols; ++x) {
      if (!on(mask, x, y)) continue;
      if (!on(mask, x, y - 1)) out[y * w + x] |= 1 << 0;            // top: (x, y) -> (x + 1, y)
      if (!on(mask, x + 1, y)) out[y * w + x + 1] |= 1 << 1;        // right: (x + 1, y) -> down
      if (!on(mask, x, y + 1)) out[(y + 1) * w + x + 1] |= 1 << 2;  // bottom: -> (x, y + 1)
      if (!on(mask, x - 1, y)) out[(y + 1) * w + x] |= 1 << 3;      // left: (x, y + 1) -> up
    }
  }
  return out;
}

// The boundary as closed loops of pixel corners, each vertex a corner where the outline turns.
// Where two pixels touch only at a corner, the loop turns right (keeps to the pixel it came
// along), so diagonal neighbours belong to separate loops unless joined through edge neighbours.
// Region outlines run clockwise as seen (positive shoelace area in y-down coordinates), holes
// anticlockwise.
std::vector<std::vector<cv::Point>> boundary_loops(const cv::Mat& mask) {
  const int w = mask.cols + 1;
  const std::vector<std::uint8_t> all = boundary_edges(mask);
  std::vector<std::uint8_t> out = all;  // the edges not yet in a loop
  std::vector<std::vector<cv::Point>> loops;
  for (std::size_t start = 0; start < out.size(); ++start) {
    while (out[start]) {
      int d = 0;
      while (!(out[start] >> d & 1)) ++d;
      std::vector<int> dirs;
      int x = static_cast<int>(start % w), y = static_cast<int>(start / w);
      std::vector<cv::Point> corners;
      for (;;) {
        out[y * w + x] &= static_cast<std::uint8_t>(~(1 << d));
        corners.emplace_back(x, y);
        dirs.push_back(d);
        x += kDx[d], y += kDy[d];
        // the edge to follow, chosen among all of the corner's edges (used or not): the right
        // turn, else straight on, else the left turn; used, it is the loop's first
        const std::uint8_t next = all[y * w + x];
        const int right = (d + 1) % 4, left = (d + 3) % 4;
        d = next >> right & 1 ? right : next >> d & 1 ? d : left;
        if (!(out[y * w + x] >> d & 1)) break;
      }
      // the corners where the direction changes (closed: the last edge leads into the first)
      std::vector<cv::Point> loop;
      for (std::size_t i = 0; i < dirs.size(); ++i) {
        if (dirs[i] != dirs[(i + dirs.size() - 1) % dirs.size()]) loop.push_back(corners[i]);
      }
      loops.push_back(std::move(loop));
    }
  }
  return loops;
}

long twice_signed_area(const std::vector<cv::Point>& loop) {
  long a = 0;
  for (std::size_t i = 0; i < loop.size(); ++i) {
    const cv::Point& p = loop[i];
    const cv::Point& q = loop[(i + 1) % loop.size()];
    a += static_cast<long>(p.x) * q.y - static_cast<long>(q.x) * p.y;
  }
  return a;
}

}  // namespace

Json coco_segmentation(const cv::Mat& mask) {
  const std::vector<std::vector<cv::Point>> loops = boundary_loops(mask);
  const bool holes = std::any_of(loops.begin(), loops.end(),
                                 [](const auto& l) { return twice_signed_area(l) < 0; });
  if (!holes) {
    Json polygons = Json::array();
    for (const auto& loop : loops) {
      Json p = Json::array();
      for (const cv::Point& v : loop) p.insert(p.end(), {v.x, v.y});
      polygons.push_back(p);
    }
    return polygons;
  }
  // COCO's uncompressed RLE: run lengths over the pixels in column-major order, starting with a
  // run of background (0 when the first pixel is the region's).
  Json counts = Json::array();
  bool value = false;
  long run = 0;
  for (int x = 0; x < mask.cols; ++x) {
    for (int y = 0; y < mask.rows; ++y) {
      if (on(mask, x, y) != value) {
        counts.push_back(run);
        value = !value, run = 0;
      }
      ++run;
    }
  }
  counts.push_back(run);
  return {{"size", {mask.rows, mask.cols}}, {"counts", counts}};
}

void add_mask_labels(Json& cam, const std::string& camera_name, const TagMasks& masks) {
  cam["depth_image"] = camera_name + kDepthSuffix;
  cam["mask_image"] = camera_name + kMaskSuffix;
  cam["mask_visib_image"] = camera_name + kMaskVisibSuffix;
  cam["depth_scale_mm"] = kDepthScaleMm;
  cam["tag_pixels_valid_depth"] = masks.valid;
  const auto box = [](const std::optional<PixelBox>& b) {
    return b ? Json::array({b->x0, b->y0, b->x1, b->y1}) : Json(nullptr);
  };
  cam["tag_extent_px"] = {{"mask", box(masks.box)}, {"mask_visib", box(masks.box_visib)}};
  cam["tag_outline_visible_px"] = mask_polygons(masks.mask_visib);
}

}  // namespace sm7::app
