#pragma once
// The labels of one dataset sample that are measured rather than drawn: per camera, how much of the
// tag the obstacles and the robot hide (from segmentation renders of the tag alone and of the whole
// scene) and what the detector
// found, with its error against the ground truth.
#include <map>
#include <optional>
#include <vector>

#include "app/dataset/draws.hpp"
#include "app/infra/json_util.hpp"
#include "sim/camera_geometry.hpp"
#include "sim/tag_geometry.hpp"
#include "vision/tag_detector.hpp"

namespace sm7::app {

// The tag's pixels in one camera: `unoccluded` is the segmentation (geom ids, row-major) with the
// tag alone drawn (sim::Renderer::render_geom_alone: its whole silhouette), `occluded` the full
// scene's, obstacles in place. obstacle_of_geom maps an obstacle's geom id to its index in the
// sample's obstacle list; every other geom drawn over the tag is the robot's own (arm, tool,
// pedestal: the robot model holds every geom of the scene but the obstacles).
struct TagPixels {
  long unoccluded = 0;                   // the tag's full (amodal) mask
  long visible = 0;                      // of those, still the tag in the full scene
  int x0 = 0, y0 = 0, x1 = -1, y1 = -1;  // the visible pixels' extent (x1 < x0: none)
  std::map<int, long> covered_by;        // obstacle index -> tag pixels it covers
  long covered_by_robot = 0;             // tag pixels the robot's own geoms cover
};
TagPixels count_tag_pixels(const std::vector<int>& unoccluded, const std::vector<int>& occluded,
                           int tag_geom, int width_px, const std::map<int, int>& obstacle_of_geom);

// The robot as an occluder in a camera block's `occluders`: its own geoms together, one entry.
inline constexpr const char* kRobotOccluder = "robot";

// Adds to a camera block: tag_pixels_unoccluded, tag_pixels_visible, visib_fract,
// tag_bbox_visible_px ([x, y, width, height] in pixel edges) and occluders (each obstacle that
// covers some of the tag, in the sample's order, then kRobotOccluder when the robot does).
void add_visibility_labels(Json& cam, const TagPixels& pixels,
                           const std::vector<ObstacleDraw>& obstacles);

// The detection block: centre, corners, decision margin and errors against the projection of the
// tag's true centre and corners; null when there was no unique detection.
Json detection_label(const std::optional<vision::Detection>& found, const sim::CameraGeometry& g,
                     const sim::TagPose& tag);

// The obstacles as drawn and placed (name, shape, size, grey, role, camera, distance, offset, pose).
// The sample's drawn look (labels.json's `appearance`): textures, key light, tag size, colour.
Json appearance_labels(const AppearanceDraw& look, bool rgb);

Json obstacle_labels(const std::vector<ObstacleDraw>& obstacles,
                     const std::vector<sim::CameraGeometry>& cams);

}  // namespace sm7::app
