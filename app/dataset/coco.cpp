#include "app/dataset/coco.hpp"

#include "app/dataset/files.hpp"
#include "app/dataset/masks.hpp"
#include "app/infra/errors.hpp"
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

// The segmentation of a camera's visible mask, read from its PNG in the sample's folder.
Json segmentation_of(const std::filesystem::path& sample_dir, const Json& cam) {
  const std::filesystem::path path = sample_dir / cam.at("mask_visib_image").get<std::string>();
  const cv::Mat mask = read_png(path);
  if (mask.empty() || mask.type() != CV_8U || mask.cols != cam.at("width_px").get<int>() ||
      mask.rows != cam.at("height_px").get<int>())
    throw UserError(path.string() + ": expected an 8-bit grey PNG mask of " +
                    cam.at("width_px").dump() + " x " + cam.at("height_px").dump() + " px");
  return coco_segmentation(mask);
}

}  // namespace

Json coco_annotations(const std::vector<Json>& labels, const Json& dataset,
                      const std::filesystem::path& dir) {
  Json sigmas = Json::array();
  for (double s : kTagKeypointSigmas) sigmas.push_back(s);
  Json coco;
  coco["info"] = {
      {"description", "sm7sim occlusion dataset " + dataset.value("name", "")},
      {"spec_identity", dataset.value("spec_identity", "")},
      {"kpt_oks_sigmas", sigmas},
      {"keypoint_convention", "pixel indices: the centre of pixel (0, 0) is (0, 0) (" +
                                  std::string(kPixelConvention) + ")"},
      {"bbox_and_segmentation_convention",
       "pixel edges: the image's top-left corner is (0, 0), pixel (i, j) spans [i, i + 1] x [j, "
       "j + 1]; polygons run along pixel edges (a mask with a hole: uncompressed RLE), so COCO's "
       "annToMask gives the mask exactly"},
      {"region",
       "the tool tag's visible face (black square and white border): segmentation, area and "
       "bbox; keypoints P and the black square's corners lie on it"}};
  coco["licenses"] = Json::array();
  coco["images"] = Json::array();
  coco["annotations"] = Json::array();
  coco["categories"] = Json::array(
      {{{"id", kTagCategoryId},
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
      Json image = {
          {"id", id},
          {"file_name", sample_dir_name(index) + "/" + cam.at("image").get<std::string>()},
          {"width", cam.at("width_px")},
          {"height", cam.at("height_px")},
          {"sample", index},
          {"camera", cam.at("name")}};
      // A timed sample's image (docs/datasets.md, "Timing"): its sensor's timing and the instant
      // its mask, box and area refer to, ms after the trigger.
      if (const auto t = cam.find("timing"); t != cam.end())
        for (const char* key :
             {"exposure_ms", "line_time_us", "latency_ms", "reference_time_ms", "blur_px"})
          image[key] = t->at(key);
      coco["images"].push_back(image);
      if (cam.at("tag_pixels_visible").get<long>() == 0) continue;  // nothing of the tag to see
      Json keypoints = Json::array();
      int labelled = 0;
      add_keypoint(cam.at("P"), keypoints, labelled);
      for (const Json& corner : cam.at("tag_corners")) add_keypoint(corner, keypoints, labelled);
      const Json& e = cam.at("tag_extent_px").at("mask_visib");  // first and last pixel, inclusive
      const int x0 = e[0], y0 = e[1], x1 = e[2], y1 = e[3];
      Json occluders = Json::array();
      for (const Json& o : cam.at("occluders")) occluders.push_back(o.at("name"));
      Json annotation = {{"id", id},
                         {"image_id", id},
                         {"category_id", kTagCategoryId},
                         {"segmentation", segmentation_of(dir / sample_dir_name(index), cam)},
                         {"area", cam.at("tag_pixels_visible")},
                         {"bbox", {x0, y0, x1 - x0 + 1, y1 - y0 + 1}},
                         {"iscrowd", 0},
                         {"keypoints", keypoints},
                         {"num_keypoints", labelled},
                         {"tag_id", 0},
                         {"visib_fract", cam.at("visib_fract")},
                         {"px_count_all", cam.at("tag_pixels_unoccluded")},
                         {"occluders", occluders},
                         {"detected", !cam.at("detection").is_null()}};
      // Timed: each keypoint's own instant (the mid-exposure of its row) and blur extent.
      if (cam.contains("timing")) {
        Json times = Json::array(), blur = Json::array();
        times.push_back(cam.at("P").at("time_ms"));
        blur.push_back(cam.at("P").at("blur_px"));
        for (const Json& corner : cam.at("tag_corners")) {
          times.push_back(corner.at("time_ms"));
          blur.push_back(corner.at("blur_px"));
        }
        annotation["keypoint_times_ms"] = times;
        annotation["keypoint_blur_px"] = blur;
      }
      coco["annotations"].push_back(annotation);
    }
  }
  return coco;
}

}  // namespace sm7::app
