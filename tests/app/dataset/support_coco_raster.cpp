#include "support_coco_raster.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>

namespace sm7::app::testing {

std::vector<std::uint32_t> coco_rle_from_polygon(const std::vector<double>& xy, int rows,
                                                 int cols) {
  // As maskApi.c: upsample by 5 and walk every edge densely (a DDA, each edge walked from its
  // lower end along its longer axis, so an edge gives the same points either way round).
  const double scale = 5;
  const std::size_t k = xy.size() / 2;
  const long h = rows, w = cols;
  std::vector<int> x(k + 1), y(k + 1);
  for (std::size_t j = 0; j < k; ++j) x[j] = static_cast<int>(scale * xy[2 * j] + .5);
  for (std::size_t j = 0; j < k; ++j) y[j] = static_cast<int>(scale * xy[2 * j + 1] + .5);
  x[k] = x[0], y[k] = y[0];
  std::vector<int> u, v;
  for (std::size_t j = 0; j < k; ++j) {
    int xs = x[j], xe = x[j + 1], ys = y[j], ye = y[j + 1];
    const int dx = std::abs(xe - xs), dy = std::abs(ys - ye);
    const bool flip = (dx >= dy && xs > xe) || (dx < dy && ys > ye);
    if (flip) std::swap(xs, xe), std::swap(ys, ye);
    // a repeated vertex (dx = dy = 0) makes s 0 / 0 in C; its one point repeats the previous u,
    // so its v is never read: 0 here
    const double s = dx >= dy ? (dx ? double(ye - ys) / dx : 0.0) : double(xe - xs) / dy;
    if (dx >= dy) {
      for (int d = 0; d <= dx; ++d) {
        const int t = flip ? dx - d : d;
        u.push_back(t + xs), v.push_back(static_cast<int>(ys + s * t + .5));
      }
    } else {
      for (int d = 0; d <= dy; ++d) {
        const int t = flip ? dy - d : d;
        v.push_back(t + ys), u.push_back(static_cast<int>(xs + s * t + .5));
      }
    }
  }
  // Where the walk steps across a pixel column's centre (upsampled x = 5 i + 2 .. 5 i + 3), the
  // boundary point (i, ceil(y)) of the step's upper y, clamped to [0, h].
  std::vector<long> a;
  for (std::size_t j = 1; j < u.size(); ++j) {
    if (u[j] == u[j - 1]) continue;
    double xd = u[j] < u[j - 1] ? u[j] : u[j] - 1;
    xd = (xd + .5) / scale - .5;
    if (std::floor(xd) != xd || xd < 0 || xd > double(w - 1)) continue;
    double yd = v[j] < v[j - 1] ? v[j] : v[j - 1];
    yd = (yd + .5) / scale - .5;
    yd = yd < 0 ? 0 : yd > double(h) ? double(h) : yd;
    yd = std::ceil(yd);
    a.push_back(static_cast<long>(xd) * h + static_cast<long>(yd));
  }
  // Each boundary point toggles the pixels from it on in column-major order: sorted, the gaps are
  // the runs; a zero gap (two toggles at one pixel) joins the runs either side.
  a.push_back(h * w);
  std::sort(a.begin(), a.end());
  long p = 0;
  for (long& t : a) {
    const long next = t;
    t -= p;
    p = next;
  }
  std::vector<std::uint32_t> b;
  std::size_t j = 0;
  b.push_back(static_cast<std::uint32_t>(a[j++]));
  while (j < a.size()) {
    if (a[j] > 0) {
      b.push_back(static_cast<std::uint32_t>(a[j++]));
    } else {
      ++j;
      if (j < a.size()) b.back() += static_cast<std::uint32_t>(a[j++]);
    }
  }
  return b;
}

namespace {

// maskApi.c rleDecode: runs alternate 0, 1, 0, ... over the pixels in column-major order; into
// `mask` as a union (merge of several polygons).
void decode_into(const std::vector<std::uint32_t>& counts, int rows, int cols,
                 std::vector<std::uint8_t>& mask) {
  long n = 0, total = 0;
  for (std::uint32_t c : counts) total += c;
  if (total != static_cast<long>(rows) * cols) {
    ADD_FAILURE() << "run lengths of " << total << " pixels for " << rows * cols;
    return;
  }
  bool value = false;
  for (std::uint32_t c : counts) {
    for (std::uint32_t i = 0; i < c; ++i, ++n)
      if (value) mask[static_cast<std::size_t>(n % rows) * cols + n / rows] = 1;
    value = !value;
  }
}

}  // namespace

std::vector<std::uint8_t> coco_ann_to_mask(const nlohmann::json& segmentation, int rows, int cols) {
  std::vector<std::uint8_t> mask(static_cast<std::size_t>(rows) * cols, 0);
  if (segmentation.is_array()) {
    // frPyObjects: a list whose first entry has 4 numbers is a list of boxes, not polygons
    if (segmentation.empty() || segmentation[0].size() == 4) {
      ADD_FAILURE() << "COCO's API does not read this as polygons: " << segmentation.dump();
      return mask;
    }
    for (const auto& polygon : segmentation)
      decode_into(coco_rle_from_polygon(polygon.get<std::vector<double>>(), rows, cols), rows, cols,
                  mask);
    return mask;
  }
  if (!segmentation.is_object() || !segmentation.contains("counts") ||
      !segmentation["counts"].is_array() ||
      segmentation.value("size", nlohmann::json()) != nlohmann::json({rows, cols})) {
    ADD_FAILURE() << "not uncompressed RLE of " << rows << " x " << cols << ": "
                  << segmentation.dump().substr(0, 200);
    return mask;
  }
  decode_into(segmentation["counts"].get<std::vector<std::uint32_t>>(), rows, cols, mask);
  return mask;
}

}  // namespace sm7::app::testing
