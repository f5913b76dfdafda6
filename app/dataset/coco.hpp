#pragma once
// The dataset's COCO keypoints file (annotations.json): one image per (sample, camera), one
// category "tag" with five keypoints, one annotation per image in which some of the tag is
// visible. Ids come from (sample index, camera), so the file made from merged shards is byte for
// byte the one an unsharded run makes.
//
// The region of an annotation is the tool tag's visible face: the pixels where the tag plate (its
// black square and its white border) is drawn with the obstacles in place (the sample's
// <camera>_mask_visib.png). `segmentation` is that mask as coco_segmentation (masks.hpp) writes
// it: polygons along its pixel edges, or uncompressed RLE where the mask has a hole, either of
// which COCO's annToMask turns into the mask exactly; `area` is its pixel count, `bbox` its
// pixels' box; `iscrowd` is 0 whatever the segmentation's form (one tag; COCO's crowd regions are
// groups of objects, which COCOeval matches otherwise).
// Boxes and polygons use COCO's pixel-edge coordinates: the image's top-left corner is (0, 0) and
// pixel (i, j) spans [i, i + 1] x [j, j + 1], so bbox = [x_first, y_first, x_last - x_first + 1,
// y_last - y_first + 1].
//
// The keypoints lie on that face: P (the tag's centre), then the black square's corners in
// libapriltag's order (bottom-left, bottom-right, top-right, top-left seen from the front), as
// pixel coordinates in the project's convention, which is the one COCO's keypoints use: the centre
// of pixel (0, 0) is (0, 0) (core/gray_image.hpp; no 0.5 is added). Visibility v = 2 labelled and
// visible, v = 1 labelled but hidden (an occluder, or the robot, between the camera and the point:
// a MuJoCo ray cast), v = 0 outside the image (x = y = 0); num_keypoints counts v > 0.
//
// COCO's keypoint evaluation (OKS) needs one sigma per keypoint: kTagKeypointSigmas, written into
// the file's info. COCO's default sigmas are for its 17 person keypoints and do not apply.
#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace sm7::app {

// OKS sigmas of the five keypoints. OKS counts a keypoint error d as exp(-d^2 / (2 area (2 sigma)^2)),
// so 0.025 gives the weight exp(-1/2) to an error of 5 % of the square root of the visible face's
// area (about 2 px for a 40 x 40 px tag): the tag's corners are point features, located far more
// tightly than a person's joints (COCO's sigmas 0.025 for eyes to 0.107 for hips).
inline constexpr std::array<double, 5> kTagKeypointSigmas{0.025, 0.025, 0.025, 0.025, 0.025};
inline constexpr const char* kCocoFile = "annotations.json";
inline constexpr int kTagCategoryId = 1;

// COCO image id of (sample, camera) for a dataset with `cameras` cameras: index * cameras + camera
// + 1. The annotation of an image has the image's id.
long coco_image_id(int index, int camera, int cameras);

// labels: every sample's labels.json, ascending index; dir: the dataset folder, whose samples'
// visible masks (PNG) give the segmentations (UserError naming a file that is not such a mask).
nlohmann::ordered_json coco_annotations(const std::vector<nlohmann::ordered_json>& labels,
                                        const nlohmann::ordered_json& dataset,
                                        const std::filesystem::path& dir);

}  // namespace sm7::app
