#pragma once
// The dataset's COCO keypoints file (annotations.json): one image per (sample, camera), one
// category "tag" with five keypoints (P, then the tag corners in libapriltag's order), one
// annotation per image in which the tag is rendered. Ids come from (sample index, camera), so the
// file made from merged shards is byte for byte the one an unsharded run makes.
//
// Keypoint visibility per COCO: v = 2 labelled and visible, v = 1 labelled but hidden (an occluder,
// or the robot, between the camera and the point: a MuJoCo ray cast), v = 0 outside the image
// (x = y = 0). Coordinates use the project's pixel convention (centre of pixel (0, 0) at (0, 0));
// add 0.5 for tools whose origin is the top-left corner of the image.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace sm7::app {

// COCO image id of (sample, camera) for a dataset with `cameras` cameras: index * cameras + camera
// + 1.
long coco_image_id(int index, int camera, int cameras);

// labels: every sample's labels.json, ascending index.
nlohmann::ordered_json coco_annotations(const std::vector<nlohmann::ordered_json>& labels,
                                        const nlohmann::ordered_json& dataset);

}  // namespace sm7::app
