#include "app/dataset/coco.hpp"

#include <algorithm>
#include <cmath>

#include "app/dataset/files.hpp"
#include "app/infra/json_util.hpp"
#include "core/gray_image.hpp"

namespace sm7::app {
using Json = nlohmann::ordered_json;

long coco_image_id(int index, int camera, int cameras) {
  return static_cast<long>(index) * cameras + camera + 1;
}

namespace {

void add_keypoint(const Json& point, Json& keypoints, int& labelled) {
  if (!point.at("in_image").get<bool>()) {
    keypoints.insert(keypoints.end(), {0.0, 0.0, 0});
    return;
  }
  const Json& px = point.at("pixel_px");
  keypoints.insert(keypoints.end(), {px[0], px[1], point.at("visible").get<bool>() ? 2 : 1});
  ++labelled;
}

}  // namespace

Json coco_annotations(const std::vector<Json>& labels, const Json& dataset) {
  Json coco;
  coco["info"] = {{"description", "sm7sim occlusion dataset " + dataset.value("name", "")},
                  {"spec_identity", dataset.value("spec_identity", "")},
                  {"pixel_convention", kPixelConvention}};
  coco["images"] = Json::array();
  coco["annotations"] = Json::array();
  coco["categories"] = Json::array(
      {{{"id", 1},
        {"name", "tag"},
        {"supercategory", "marker"},
        {"keypoints",
         {"P", "corner_bottom_left", "corner_bottom_right", "corner_top_right", "corner_top_left"}},
        {"skeleton", Json::array({{2, 3}, {3, 4}, {4, 5}, {5, 2}})}}});
  for (const Json& L : labels) {
    const int index = L.at("index").get<int>();
    const Json& cams = L.at("cameras");
    const int n = static_cast<int>(cams.size());
    for (int c = 0; c < n; ++c) {
      const Json& cam = cams[c];
      const long id = coco_image_id(index, c, n);
      coco["images"].push_back(
          {{"id", id},
           {"file_name", sample_dir_name(index) + "/" + cam.at("image").get<std::string>()},
           {"width", cam.at("width_px")},
           {"height", cam.at("height_px")},
           {"sample", index},
           {"camera", cam.at("name")}});
      if (cam.at("tag_pixels_unoccluded").get<long>() == 0) continue;  // the tag is not rendered
      Json keypoints = Json::array();
      int labelled = 0;
      add_keypoint(cam.at("P"), keypoints, labelled);
      for (const Json& corner : cam.at("tag_corners")) add_keypoint(corner, keypoints, labelled);
      // The amodal box: the projected corners, clipped to the image (pixel edges).
      double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
      for (const Json& corner : cam.at("tag_corners")) {
        if (corner.at("pixel_px").is_null()) continue;
        x0 = std::min(x0, corner["pixel_px"][0].get<double>()),
        x1 = std::max(x1, corner["pixel_px"][0].get<double>());
        y0 = std::min(y0, corner["pixel_px"][1].get<double>()),
        y1 = std::max(y1, corner["pixel_px"][1].get<double>());
      }
      const double w = cam.at("width_px").get<double>(), h = cam.at("height_px").get<double>();
      x0 = std::clamp(x0, -0.5, w - 0.5), x1 = std::clamp(x1, -0.5, w - 0.5);
      y0 = std::clamp(y0, -0.5, h - 0.5), y1 = std::clamp(y1, -0.5, h - 0.5);
      Json occluders = Json::array();
      for (const Json& o : cam.at("occluders")) occluders.push_back(o.at("name"));
      coco["annotations"].push_back({{"id", id},
                                     {"image_id", id},
                                     {"category_id", 1},
                                     {"tag_id", 0},
                                     {"keypoints", keypoints},
                                     {"num_keypoints", labelled},
                                     {"bbox", {x0, y0, x1 - x0, y1 - y0}},
                                     {"bbox_visib", cam.at("tag_bbox_visible_px")},
                                     {"area", cam.at("tag_pixels_visible")},
                                     {"iscrowd", 0},
                                     {"visib_fract", cam.at("visib_fract")},
                                     {"px_count_all", cam.at("tag_pixels_unoccluded")},
                                     {"px_count_visib", cam.at("tag_pixels_visible")},
                                     {"occluders", occluders},
                                     {"detected", !cam.at("detection").is_null()}});
    }
  }
  return coco;
}

}  // namespace sm7::app
