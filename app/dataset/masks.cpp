#include "app/dataset/masks.hpp"

#include <algorithm>
#include <cmath>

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
