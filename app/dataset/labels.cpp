#include "app/dataset/labels.hpp"

#include <algorithm>

#include "app/scenario/dataset_spec.hpp"
#include "sim/scene_builder.hpp"

namespace sm7::app {

TagPixels count_tag_pixels(const std::vector<int>& unoccluded, const std::vector<int>& occluded,
                           int tag_geom, int width_px, const std::map<int, int>& obstacle_of_geom) {
  TagPixels t;
  t.x0 = width_px, t.y0 = static_cast<int>(unoccluded.size() / std::max(width_px, 1));
  for (std::size_t i = 0; i < occluded.size(); ++i) {
    if (unoccluded[i] != tag_geom) continue;
    ++t.unoccluded;
    if (occluded[i] == tag_geom) {
      ++t.visible;
      const int x = static_cast<int>(i % width_px), y = static_cast<int>(i / width_px);
      t.x0 = std::min(t.x0, x), t.y0 = std::min(t.y0, y);
      t.x1 = std::max(t.x1, x), t.y1 = std::max(t.y1, y);
    } else if (const auto it = obstacle_of_geom.find(occluded[i]); it != obstacle_of_geom.end()) {
      ++t.covered_by[it->second];
    } else if (occluded[i] >= 0) {
      ++t.covered_by_robot;
    }
  }
  return t;
}

void add_visibility_labels(Json& cam, const TagPixels& t,
                           const std::vector<ObstacleDraw>& obstacles) {
  cam["tag_pixels_unoccluded"] = t.unoccluded;
  cam["tag_pixels_visible"] = t.visible;
  cam["visib_fract"] =
      t.unoccluded > 0 ? Json(static_cast<double>(t.visible) / static_cast<double>(t.unoccluded))
                       : Json(nullptr);
  // [x, y, width, height] of the visible tag pixels, pixel edges (pixel i spans i - 0.5 .. i + 0.5).
  cam["tag_bbox_visible_px"] =
      t.visible > 0 ? Json::array({t.x0 - 0.5, t.y0 - 0.5, t.x1 - t.x0 + 1.0, t.y1 - t.y0 + 1.0})
                    : Json(nullptr);
  cam["occluders"] = Json::array();
  for (const auto& [k, pixels] : t.covered_by) {
    cam["occluders"].push_back({{"name", obstacles[k].spec.name}, {"tag_pixels_covered", pixels}});
  }
  if (t.covered_by_robot > 0)
    cam["occluders"].push_back(
        {{"name", kRobotOccluder}, {"tag_pixels_covered", t.covered_by_robot}});
}

Json detection_label(const std::optional<vision::Detection>& found, const sim::CameraGeometry& g,
                     const sim::TagPose& tag) {
  if (!found) return nullptr;
  Json det;
  det["centre_px"] = to_json_vec(found->centre);
  det["corners_px"] = Json::array();
  double worst = 0.0;
  for (int i = 0; i < 4; ++i) {
    det["corners_px"].push_back(to_json_vec(found->corners[i]));
    if (const auto truth = g.project(tag.corners_mm[i]))
      worst = std::max(worst, (found->corners[i] - *truth).norm());
  }
  det["decision_margin"] = found->decision_margin;
  const auto truth = g.project(tag.centre_mm);
  det["centre_error_px"] = truth ? Json((found->centre - *truth).norm()) : Json(nullptr);
  det["corner_error_max_px"] = worst;
  return det;
}

namespace {

Json texture_label(const std::optional<sim::TextureParams>& t) {
  if (!t) return nullptr;
  return {{"kind", sim::texture_kind_name(t->kind)},
          {"colour_a_rgb", to_json_vec(t->colour_a)},
          {"colour_b_rgb", to_json_vec(t->colour_b)},
          {"period_px", t->period_px},
          {"angle_deg", t->angle_deg},
          {"seed", seed_json(t->seed)}};
}

}  // namespace

Json appearance_labels(const AppearanceDraw& look, bool rgb) {
  Json a;
  a["floor_texture"] = texture_label(look.floor);
  a["background_texture"] = texture_label(look.background);
  a["key_light"] = look.key_light ? Json{{"azimuth_deg", look.key_light_azimuth_deg},
                                         {"elevation_deg", look.key_light_elevation_deg},
                                         {"direction", to_json_vec(look.key_light->direction)},
                                         {"diffuse", look.key_light->diffuse}}
                                  : Json(nullptr);
  a["tag_side_mm"] = 2.0 * sim::kTagFaceHalfMm * look.tag_scale;
  a["tag_black_side_mm"] = 2.0 * sim::kTagBlackHalfMm * look.tag_scale;
  a["color"] = rgb ? "rgb" : "grey";
  a["channels"] = rgb ? 3 : 1;
  return a;
}

Json obstacle_labels(const std::vector<ObstacleDraw>& obstacles,
                     const std::vector<sim::CameraGeometry>& cams) {
  Json list = Json::array();
  for (const auto& o : obstacles) {
    Json j;
    j["name"] = o.spec.name;
    j["shape"] = shape_name(o.spec.shape);
    j["half_size_mm"] = to_json_vec(o.spec.half_size_mm);
    j["grey"] = o.spec.grey;
    j["role"] = o.occluder ? "occluder" : "distractor";
    j["camera"] = o.occluder ? Json(cams[o.camera].name) : Json(nullptr);
    j["distance_mm"] = o.distance_mm;
    j["lateral_offset"] = o.occluder ? Json(o.lateral_offset) : Json(nullptr);
    j["position_mm"] = to_json_vec(o.p_W_mm);
    j["R_WB"] = matrix_json(o.R_WB);
    list.push_back(j);
  }
  return list;
}

}  // namespace sm7::app
