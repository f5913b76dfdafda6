#include "sim/lens_distortion.hpp"

#include <opencv2/calib3d.hpp>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

#include "sim/scene_spec.hpp"

namespace sm7::sim {
namespace {

cv::Matx33d camera_matrix(const Intrinsics& K) {
  return {K.fx_px, 0.0, K.cx_px, 0.0, K.fy_px, K.cy_px, 0.0, 0.0, 1.0};
}

cv::Matx<double, 1, 5> coefficients(const Distortion& d) {
  return {d.k1, d.k2, d.p1, d.p2, d.k3};
}

// Every pixel centre of the image, row by row.
std::vector<cv::Point2d> pixel_grid(int width_px, int height_px) {
  std::vector<cv::Point2d> px;
  px.reserve(static_cast<std::size_t>(width_px) * height_px);
  for (int v = 0; v < height_px; ++v)
    for (int u = 0; u < width_px; ++u) px.emplace_back(u, v);
  return px;
}

// The largest radius, in distorted normalized coordinates, of the image's corners.
double corner_radius(const Intrinsics& K, int width_px, int height_px) {
  double r = 0.0;
  for (const double u : {-0.5, width_px - 0.5})
    for (const double v : {-0.5, height_px - 0.5})
      r = std::max(r, std::hypot((u - K.cx_px) / K.fx_px, (v - K.cy_px) / K.fy_px));
  return r;
}

}  // namespace

Eigen::Vector2d lens_project(const Intrinsics& K, const Distortion& d, const Eigen::Vector3d& p_C) {
  const std::vector<cv::Point3d> points{{p_C.x(), p_C.y(), p_C.z()}};
  std::vector<cv::Point2d> px;
  cv::projectPoints(points, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), camera_matrix(K),
                    coefficients(d), px);
  return {px[0].x, px[0].y};
}

namespace {

// The rays (normalized coordinates) the pixels see, their bounding box, and for the sensor's image
// how closely cv::projectPoints gives each pixel back.
struct Survey {
  std::vector<cv::Point2d> rays;
  double x0 = HUGE_VAL, x1 = -HUGE_VAL, y0 = HUGE_VAL, y1 = -HUGE_VAL;
  double max_round_trip_px = 0.0;
};

Survey survey(const Intrinsics& K, const Distortion& d, const std::vector<cv::Point2d>& pixels,
              LensImage image) {
  Survey s;
  if (image == LensImage::kSensor) {
    // A fixed 30 iterations (OpenCV's default of 5 is too few for strong distortion; an EPS
    // criterion re-projects every point at every iteration, ten times slower); the round trip
    // below proves convergence.
    cv::undistortPoints(pixels, s.rays, camera_matrix(K), coefficients(d), cv::noArray(),
                        cv::noArray(), cv::TermCriteria(cv::TermCriteria::COUNT, 30, 0.0));
    std::vector<cv::Point3d> rays3;
    rays3.reserve(s.rays.size());
    for (const auto& p : s.rays) rays3.emplace_back(p.x, p.y, 1.0);
    std::vector<cv::Point2d> back;
    cv::projectPoints(rays3, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), camera_matrix(K),
                      coefficients(d), back);
    for (std::size_t i = 0; i < back.size(); ++i) {
      const double e = std::hypot(back[i].x - pixels[i].x, back[i].y - pixels[i].y);
      s.max_round_trip_px = std::isfinite(e) ? std::max(s.max_round_trip_px, e) : HUGE_VAL;
    }
  } else {
    s.rays.reserve(pixels.size());
    for (const auto& p : pixels)
      s.rays.emplace_back((p.x - K.cx_px) / K.fx_px, (p.y - K.cy_px) / K.fy_px);
  }
  for (const auto& p : s.rays) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) continue;  // max_round_trip_px says so
    s.x0 = std::min(s.x0, p.x), s.x1 = std::max(s.x1, p.x);
    s.y0 = std::min(s.y0, p.y), s.y1 = std::max(s.y1, p.y);
  }
  return s;
}

// The ideal image over the survey's rays: square pixels of focal length f = max(fx, fy) (no coarser
// than the sensor's in either axis), its pixel centres at left + (i + 0.5) / f, top + (j + 0.5) / f,
// covering the rays with the margin. Returns (i0, j0), the ideal image's principal point.
Eigen::Vector2d ideal_view(const Intrinsics& K, const Survey& s, LensRemap& r) {
  const double f = std::max(K.fx_px, K.fy_px);
  const double left = s.x0 - kRemapMarginPx / f, top = s.y0 - kRemapMarginPx / f;
  r.ideal_width_px = static_cast<int>(std::ceil((s.x1 - left) * f)) + kRemapMarginPx;
  r.ideal_height_px = static_cast<int>(std::ceil((s.y1 - top) * f)) + kRemapMarginPx;
  const double i0 = -left * f - 0.5, j0 = -top * f - 0.5;
  r.ideal_frustum = frustum_from_pixels(f, i0, j0, r.ideal_width_px, r.ideal_height_px);
  r.max_round_trip_px = s.max_round_trip_px;
  return {i0, j0};
}

// The remap's two maps: the ideal image's point that image pixel (u, v) takes (`at`).
template <typename At>
void fill_maps(LensRemap& r, int width_px, int height_px, At at) {
  r.map_x.create(height_px, width_px, CV_32FC1);
  r.map_y.create(height_px, width_px, CV_32FC1);
  for (int v = 0; v < height_px; ++v) {
    float* mx = r.map_x.ptr<float>(v);
    float* my = r.map_y.ptr<float>(v);
    for (int u = 0; u < width_px; ++u) {
      const cv::Point2d p = at(u, v);
      mx[u] = static_cast<float>(p.x);
      my[u] = static_cast<float>(p.y);
    }
  }
}

}  // namespace

LensRemap make_lens_remap(const Intrinsics& K, const Distortion& d, int width_px, int height_px,
                          LensImage image) {
  const Survey s = survey(K, d, pixel_grid(width_px, height_px), image);
  LensRemap r;
  const Eigen::Vector2d principal = ideal_view(K, s, r);
  const double f = std::max(K.fx_px, K.fy_px);
  fill_maps(r, width_px, height_px, [&](int u, int v) {
    const cv::Point2d& p = s.rays[static_cast<std::size_t>(v) * width_px + u];
    return cv::Point2d(principal.x() + f * p.x, principal.y() + f * p.y);
  });
  return r;
}

LensRemap make_label_remap(const Intrinsics& K, int width_px, int height_px, int scale) {
  const bool x_larger = K.fx_px >= K.fy_px;
  const double f = scale * std::max(K.fx_px, K.fy_px);
  // Ideal pixels per image pixel along each axis: exactly scale along the larger focal length's.
  const double sx = x_larger ? scale : f / K.fx_px, sy = x_larger ? f / K.fy_px : scale;
  LensRemap r;
  // Image pixel (0, 0) is ideal pixel (m, m); the last one's centre is m + (w − 1) sx, m beyond it.
  const double m = kRemapMarginPx;
  r.ideal_width_px = static_cast<int>(std::ceil(m + (width_px - 1) * sx)) + kRemapMarginPx + 1;
  r.ideal_height_px = static_cast<int>(std::ceil(m + (height_px - 1) * sy)) + kRemapMarginPx + 1;
  // The ideal principal point: where the ray of image pixel (cx, cy) falls.
  r.ideal_frustum = frustum_from_pixels(f, m + K.cx_px * sx, m + K.cy_px * sy, r.ideal_width_px,
                                        r.ideal_height_px);
  fill_maps(r, width_px, height_px,
            [&](int u, int v) { return cv::Point2d(m + u * sx, m + v * sy); });
  return r;
}

std::optional<std::string> lens_problem(const Intrinsics& K, const Distortion& d, int width_px,
                                        int height_px) {
  std::ostringstream s;
  // The radial factor g(r) = r (1 + k1 r² + k2 r⁴ + k3 r⁶) must increase from 0 until it covers the
  // image's corners: g'(r) = 1 + 3 k1 r² + 5 k2 r⁴ + 7 k3 r⁶ > 0 on the way.
  const double corner = corner_radius(K, width_px, height_px);
  const double dr = 1e-4 * std::max(corner, 1e-3);
  for (double r = 0.0;; r += dr) {
    const double r2 = r * r;
    const double g = r * (1.0 + r2 * (d.k1 + r2 * (d.k2 + r2 * d.k3)));
    if (g >= corner) break;
    const double slope = 1.0 + r2 * (3.0 * d.k1 + r2 * (5.0 * d.k2 + r2 * 7.0 * d.k3));
    if (slope <= 0.0 || r > 1e3 * corner) {
      s << "a distortion that does not fold the image: the radial factor r (1 + k1 r^2 + k2 r^4 + "
           "k3 r^6) stops increasing at r = "
        << r << " (normalized), before it reaches the image's corners at " << corner;
      return s.str();
    }
  }
  // Every 4th pixel and the image's edges: the fold shows on this grid, at a 16th of the cost.
  std::vector<cv::Point2d> pixels;
  const auto steps = [](int n) {
    std::vector<int> at;
    for (int i = 0; i < n; i += 4) at.push_back(i);
    if (at.back() != n - 1) at.push_back(n - 1);
    return at;
  };
  for (const int v : steps(height_px))
    for (const int u : steps(width_px)) pixels.emplace_back(u, v);
  LensRemap remap;
  ideal_view(K, survey(K, d, pixels, LensImage::kSensor), remap);
  if (!(remap.max_round_trip_px <= kRoundTripTolerancePx)) {
    s << "a distortion that cv::undistortPoints inverts over the image (a pixel comes back "
      << remap.max_round_trip_px << " px from itself through cv::projectPoints; at most "
      << kRoundTripTolerancePx << " px expected: the distortion folds the image)";
    return s.str();
  }
  if (remap.ideal_width_px > kMaxImageSidePx || remap.ideal_height_px > kMaxImageSidePx ||
      static_cast<long>(remap.ideal_width_px) * remap.ideal_height_px > kMaxImagePixels) {
    s << "a distortion whose ideal render fits the renderer's budget (it needs "
      << remap.ideal_width_px << " x " << remap.ideal_height_px << " pixels)";
    return s.str();
  }
  return std::nullopt;
}

}  // namespace sm7::sim
