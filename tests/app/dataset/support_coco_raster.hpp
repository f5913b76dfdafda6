#pragma once
// COCO's reading of an annotation's `segmentation` into a mask, ported here from its source so that
// tests check the dataset's segmentations against COCO's rule, not against the code that writes
// them: pycocotools' annToMask (coco.py annToRLE: a list of polygons is frPyObjects + merge, the
// union of each polygon's rleFrPoly; a dict with a list of counts is uncompressed RLE), with
// rleFrPoly and rleDecode of cocoapi's common/maskApi.c.
#include <cstdint>
#include <vector>

#include <nlohmann/json.hpp>

namespace sm7::app::testing {

// Row-major, rows x cols, 1 inside. A segmentation COCO's API would read otherwise (a polygon of
// four numbers is a box to frPyObjects), or an RLE of another size, is a test failure.
std::vector<std::uint8_t> coco_ann_to_mask(const nlohmann::json& segmentation, int rows, int cols);

// maskApi.c rleFrPoly: the run lengths (column-major, the first a run of 0s) of one polygon
// [x1, y1, x2, y2, ...] rasterised into rows x cols.
std::vector<std::uint32_t> coco_rle_from_polygon(const std::vector<double>& xy, int rows, int cols);

}  // namespace sm7::app::testing
