#pragma once
// The tag's per-pixel labels of one camera image, as the dataset files hold them: its full (amodal)
// mask and its visible mask (8-bit PNG, 255 on the tag), the depth image (16-bit PNG, kDepthScaleMm
// mm per unit, 0 where nothing is drawn or the depth does not fit), the count of mask pixels with a
// valid depth, the masks' pixel extents, the visible mask's outline as polygons, and a mask as
// COCO's segmentation.
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "app/infra/json_util.hpp"

namespace sm7::app {

// The sample's files of camera <name>: <name>.png (the image), then these.
inline constexpr const char* kDepthSuffix = "_depth.png";
inline constexpr const char* kMaskSuffix = "_mask.png";
inline constexpr const char* kMaskVisibSuffix = "_mask_visib.png";
// A distorted camera's rectified view (app/dataset/bop.hpp) has the same files under the stem
// <name>_rectified: <name>_rectified.png, <name>_rectified_depth.png, ….
inline constexpr const char* kRectifiedSuffix = "_rectified";

// Depth image units: 0.1 mm per unit, so 16 bits reach 6553.5 mm (the cell is about 3 m across).
inline constexpr double kDepthScaleMm = 0.1;

struct PixelBox {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // the first and last pixel index covered, inclusive
};

struct TagMasks {
  cv::Mat mask;        // CV_8U, 255 on the tag's whole silhouette, whatever covers it (amodal)
  cv::Mat mask_visib;  // CV_8U, 255 where it is seen in the full scene, obstacles in place
  cv::Mat depth;       // CV_16U, depth in units of kDepthScaleMm, obstacles in place
  long valid = 0;      // mask pixels with a non-zero depth (BOP's px_count_valid)
  std::optional<PixelBox> box, box_visib;  // extents of mask and mask_visib (none: empty)
};

// unoccluded/occluded: geom ids per pixel (row-major) of the tag drawn alone
// (sim::Renderer::render_geom_alone) and of the full scene, obstacles in place; depth_mm: the depth
// of the full scene (sim::Renderer::render_depth_mm).
TagMasks tag_masks(const std::vector<int>& unoccluded, const std::vector<int>& occluded,
                   const std::vector<double>& depth_mm, int tag_geom, int width_px, int height_px);

// The outer outlines of a mask's regions (OpenCV findContours, RETR_EXTERNAL: holes are not
// subtracted) as polygons [x1, y1, x2, y2, ...] in the project's pixel convention
// (core/gray_image.hpp): each vertex is a boundary pixel's centre (i, j). A region too thin for
// three vertices becomes the rectangle of its pixels' edges (i - 0.5 .. i + 0.5). A drawing aid:
// filled, these polygons miss about half of each boundary pixel; coco_segmentation is exact.
Json mask_polygons(const cv::Mat& mask);

// A mask (non-zero: the region) as COCO's `segmentation`, exact under COCO's rasteriser (cocoapi
// common/maskApi.c rleFrPoly walks the edges on a grid 5 times finer and toggles each column from
// where an edge crosses its centre down, which for vertices at integer pixel corners fills exactly
// the pixels whose centre (i + 0.5, j + 0.5) lies inside; pycocotools' annToMask takes the union of
// a segmentation's polygons):
// - without holes, the outline traced along pixel edges, in COCO's pixel-edge coordinates (pixel
//   (i, j) spans [i, i + 1] x [j, j + 1]): one polygon [x1, y1, x2, y2, ...] of integer corners
//   per region (pixels joined through their sides: pixels touching only at a corner are separate
//   regions, or one outline that touches itself at that corner), clockwise as seen, a vertex
//   where the outline turns, so every polygon has at least four vertices (COCO's API reads a list
//   of four numbers as a box);
// - with a hole (background the mask encloses so that it reaches the outside not even at a
//   corner), which a union of polygons cannot leave out: COCO's uncompressed RLE {"size": [rows,
//   cols], "counts": [...]}, run lengths over the pixels in column-major order, the first a run
//   of background (0 when pixel (0, 0) is the region's).
Json coco_segmentation(const cv::Mat& mask);

// Adds to a camera block: depth_image, mask_image, mask_visib_image (the file names),
// depth_scale_mm, tag_pixels_valid_depth, tag_extent_px ({"mask", "mask_visib"}: [x0, y0, x1, y1],
// the first and last pixel index covered, or null) and tag_outline_visible_px (mask_polygons of the
// visible mask).
void add_mask_labels(Json& cam, const std::string& camera_name, const TagMasks& masks);

}  // namespace sm7::app
