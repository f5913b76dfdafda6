#pragma once
// A rectangle of an image's pixels, in core/gray_image.hpp's convention: columns [x, x + width),
// rows [y, y + height), row 0 at the top. The detector's search window (vision::Roi), a region the
// renderer draws (sim/gl_frustum.hpp) and the pixels the sensor model exposes share it.
namespace sm7 {

struct PixelRect {
  int x = 0;
  int y = 0;
  int width = 0;
  int height = 0;
  bool operator==(const PixelRect&) const = default;
  bool empty() const { return width <= 0 || height <= 0; }
};

// rect cut to [0, width) x [0, height); empty (width = height = 0) when nothing is left.
inline PixelRect clip(const PixelRect& rect, int width, int height) {
  const long long x0 = rect.x < 0 ? 0 : rect.x, y0 = rect.y < 0 ? 0 : rect.y;
  long long x1 = 1LL * rect.x + rect.width, y1 = 1LL * rect.y + rect.height;
  x1 = x1 > width ? width : x1, y1 = y1 > height ? height : y1;
  if (x1 <= x0 || y1 <= y0) return {};
  return {static_cast<int>(x0), static_cast<int>(y0), static_cast<int>(x1 - x0),
          static_cast<int>(y1 - y0)};
}

}  // namespace sm7
