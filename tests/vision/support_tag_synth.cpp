#include "support_tag_synth.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>
#include <memory>
#include <numbers>
#include <stdexcept>

#include <Eigen/Dense>

extern "C" {
#include <apriltag/apriltag.h>
#include <apriltag/tag36h11.h>
}

namespace sm7::vision::test_support {
namespace {

using Polygon = std::vector<Eigen::Vector2d>;

// The 10x10 bitmap of tag `id`, 0 = black, 1 = white, row-major, row 0 at the top.
const std::array<std::uint8_t, 100>& bitmap(int id) {
  static std::map<int, std::array<std::uint8_t, 100>> cache;
  auto it = cache.find(id);
  if (it != cache.end()) return it->second;
  std::unique_ptr<apriltag_family_t, void (*)(apriltag_family_t*)> fam(tag36h11_create(),
                                                                       tag36h11_destroy);
  if (id < 0 || id >= static_cast<int>(fam->ncodes)) throw std::invalid_argument("bad tag id");
  image_u8_t* im = apriltag_to_image(fam.get(), id);
  if (im->width != 10 || im->height != 10) throw std::runtime_error("tag36h11 bitmap is not 10x10");
  std::array<std::uint8_t, 100> bits{};
  for (int r = 0; r < 10; ++r)
    for (int c = 0; c < 10; ++c) bits[r * 10 + c] = im->buf[r * im->stride + c] > 127 ? 1 : 0;
  // Debian's libapriltag does not export image_u8_destroy; this is what it does.
  std::free(im->buf);
  std::free(im);
  return cache.emplace(id, bits).first->second;
}

// Sutherland-Hodgman: clip a polygon against the half-plane s * (p[axis] - bound) <= 0.
Polygon clip_half(const Polygon& in, int axis, double bound, double s) {
  Polygon out;
  const std::size_t n = in.size();
  for (std::size_t k = 0; k < n; ++k) {
    const Eigen::Vector2d& a = in[k];
    const Eigen::Vector2d& b = in[(k + 1) % n];
    const double da = s * (a[axis] - bound);
    const double db = s * (b[axis] - bound);
    if (da <= 0) out.push_back(a);
    if ((da < 0 && db > 0) || (da > 0 && db < 0)) out.push_back(a + (b - a) * (da / (da - db)));
  }
  return out;
}

double area(const Polygon& p) {
  double a = 0;
  for (std::size_t k = 0; k < p.size(); ++k) {
    const auto& q = p[k];
    const auto& r = p[(k + 1) % p.size()];
    a += q.x() * r.y() - r.x() * q.y();
  }
  return std::abs(a) * 0.5;
}

// Area of a convex polygon inside pixel (i, j).
double coverage(const Polygon& poly, int i, int j) {
  Polygon p = clip_half(poly, 0, i - 0.5, -1.0);
  if (p.empty()) return 0;
  p = clip_half(p, 0, i + 0.5, 1.0);
  if (p.empty()) return 0;
  p = clip_half(p, 1, j - 0.5, -1.0);
  if (p.empty()) return 0;
  p = clip_half(p, 1, j + 0.5, 1.0);
  return p.size() < 3 ? 0.0 : area(p);
}

struct Box {
  int x0, y0, x1, y1;  // inclusive pixel range
};

Box bbox(const Polygon& pts, int width, int height) {
  double xmin = 1e300, xmax = -1e300, ymin = 1e300, ymax = -1e300;
  for (const auto& p : pts) {
    xmin = std::min(xmin, p.x());
    xmax = std::max(xmax, p.x());
    ymin = std::min(ymin, p.y());
    ymax = std::max(ymax, p.y());
  }
  return {std::max(0, static_cast<int>(std::floor(xmin + 0.5))),
          std::max(0, static_cast<int>(std::floor(ymin + 0.5))),
          std::min(width - 1, static_cast<int>(std::ceil(xmax + 0.5))),
          std::min(height - 1, static_cast<int>(std::ceil(ymax + 0.5)))};
}

double cell_dn(const SynthTag& tag, int c, int r) {
  return bitmap(tag.id)[r * 10 + c] ? tag.white_dn : tag.black_dn;
}

Polygon tag_outline(const SynthTag& tag) {
  return {apply_h(tag.H_image_tag, {0, 0}), apply_h(tag.H_image_tag, {10, 0}),
          apply_h(tag.H_image_tag, {10, 10}), apply_h(tag.H_image_tag, {0, 10})};
}

bool inside_convex(const Polygon& poly, const Eigen::Vector2d& p) {
  int sign = 0;
  for (std::size_t k = 0; k < poly.size(); ++k) {
    const Eigen::Vector2d e = poly[(k + 1) % poly.size()] - poly[k];
    const Eigen::Vector2d d = p - poly[k];
    const double cr = e.x() * d.y() - e.y() * d.x();
    const int s = cr > 0 ? 1 : (cr < 0 ? -1 : 0);
    if (s != 0 && sign != 0 && s != sign) return false;
    if (s != 0) sign = s;
  }
  return true;
}

GrayImage quantise(const std::vector<double>& acc, int width, int height) {
  GrayImage img(width, height);
  for (std::size_t k = 0; k < acc.size(); ++k)
    img.pixels[k] = static_cast<std::uint8_t>(std::clamp(std::lround(acc[k]), 0L, 255L));
  return img;
}

}  // namespace

Eigen::Vector2d apply_h(const Eigen::Matrix3d& H, const Eigen::Vector2d& p) {
  const Eigen::Vector3d q = H * p.homogeneous();
  return q.hnormalized();
}

Eigen::Matrix3d homography_from_4(const std::array<Eigen::Vector2d, 4>& src,
                                  const std::array<Eigen::Vector2d, 4>& dst) {
  Eigen::Matrix<double, 8, 8> A;
  Eigen::Matrix<double, 8, 1> b;
  for (int k = 0; k < 4; ++k) {
    const double x = src[k].x(), y = src[k].y(), X = dst[k].x(), Y = dst[k].y();
    A.row(2 * k) << x, y, 1, 0, 0, 0, -X * x, -X * y;
    A.row(2 * k + 1) << 0, 0, 0, x, y, 1, -Y * x, -Y * y;
    b(2 * k) = X;
    b(2 * k + 1) = Y;
  }
  const Eigen::Matrix<double, 8, 1> h = A.fullPivLu().solve(b);
  Eigen::Matrix3d H;
  H << h(0), h(1), h(2), h(3), h(4), h(5), h(6), h(7), 1.0;
  return H;
}

std::array<Eigen::Vector2d, 4> true_corners(const SynthTag& tag) {
  return {apply_h(tag.H_image_tag, {1, 9}), apply_h(tag.H_image_tag, {9, 9}),
          apply_h(tag.H_image_tag, {9, 1}), apply_h(tag.H_image_tag, {1, 1})};
}

Eigen::Vector2d true_centre(const SynthTag& tag) {
  return apply_h(tag.H_image_tag, {5, 5});
}

namespace {

// Paints each occluder over acc: pixel_value(polygon, occluder, i, j, value so far) gives the new
// value of every pixel in the occluder's bounding box.
template <typename PixelValue>
void paint_occluders(const SynthScene& scene, std::vector<double>& acc, PixelValue pixel_value) {
  for (const SynthQuad& occ : scene.occluders) {
    const Polygon poly(occ.corners.begin(), occ.corners.end());
    const Box box = bbox(poly, scene.width, scene.height);
    for (int j = box.y0; j <= box.y1; ++j) {
      for (int i = box.x0; i <= box.x1; ++i) {
        double& out = acc[static_cast<std::size_t>(j) * scene.width + i];
        out = pixel_value(poly, occ, i, j, out);
      }
    }
  }
}

}  // namespace

GrayImage render_exact(const SynthScene& scene) {
  std::vector<double> acc(static_cast<std::size_t>(scene.width) * scene.height,
                          scene.background_dn);
  for (const SynthTag& tag : scene.tags) {
    // Image positions of the 11x11 cell-grid vertices.
    std::array<Eigen::Vector2d, 121> g;
    for (int r = 0; r <= 10; ++r)
      for (int c = 0; c <= 10; ++c) g[r * 11 + c] = apply_h(tag.H_image_tag, {c, r});
    const Eigen::Matrix3d Hinv = tag.H_image_tag.inverse();
    const Box box = bbox(tag_outline(tag), scene.width, scene.height);
    for (int j = box.y0; j <= box.y1; ++j) {
      for (int i = box.x0; i <= box.x1; ++i) {
        // The pixel's preimage is a convex quad; its cell range bounds the cells it touches.
        double umin = 1e300, umax = -1e300, vmin = 1e300, vmax = -1e300;
        for (const auto& d : {Eigen::Vector2d(-0.5, -0.5), Eigen::Vector2d(0.5, -0.5),
                              Eigen::Vector2d(0.5, 0.5), Eigen::Vector2d(-0.5, 0.5)}) {
          const Eigen::Vector2d t = apply_h(Hinv, Eigen::Vector2d(i, j) + d);
          umin = std::min(umin, t.x());
          umax = std::max(umax, t.x());
          vmin = std::min(vmin, t.y());
          vmax = std::max(vmax, t.y());
        }
        if (umax <= 0 || vmax <= 0 || umin >= 10 || vmin >= 10) continue;
        const int c0 = static_cast<int>(std::floor(umin)), c1 = static_cast<int>(std::floor(umax));
        const int r0 = static_cast<int>(std::floor(vmin)), r1 = static_cast<int>(std::floor(vmax));
        double& out = acc[static_cast<std::size_t>(j) * scene.width + i];
        if (c0 == c1 && r0 == r1) {  // inside one (convex) cell: exact without clipping
          out = cell_dn(tag, c0, r0);
          continue;
        }
        double covered = 0, sum = 0;
        for (int r = std::max(r0, 0); r <= std::min(r1, 9); ++r) {
          for (int c = std::max(c0, 0); c <= std::min(c1, 9); ++c) {
            const Polygon cell = {g[r * 11 + c], g[r * 11 + c + 1], g[(r + 1) * 11 + c + 1],
                                  g[(r + 1) * 11 + c]};
            const double a = coverage(cell, i, j);
            covered += a;
            sum += a * cell_dn(tag, c, r);
          }
        }
        out = sum + (1.0 - covered) * out;
      }
    }
  }
  paint_occluders(scene, acc,
                  [](const Polygon& poly, const SynthQuad& occ, int i, int j, double out) {
                    const double a = coverage(poly, i, j);
                    return a * occ.dn + (1.0 - a) * out;
                  });
  return quantise(acc, scene.width, scene.height);
}

GrayImage render_supersampled(const SynthScene& scene, int samples) {
  std::vector<double> acc(static_cast<std::size_t>(scene.width) * scene.height,
                          scene.background_dn);
  for (const SynthTag& tag : scene.tags) {
    const Eigen::Matrix3d Hinv = tag.H_image_tag.inverse();
    const Box box = bbox(tag_outline(tag), scene.width, scene.height);
    for (int j = box.y0; j <= box.y1; ++j) {
      for (int i = box.x0; i <= box.x1; ++i) {
        double& out = acc[static_cast<std::size_t>(j) * scene.width + i];
        double sum = 0;
        for (int sy = 0; sy < samples; ++sy) {
          for (int sx = 0; sx < samples; ++sx) {
            const Eigen::Vector2d p(i - 0.5 + (sx + 0.5) / samples, j - 0.5 + (sy + 0.5) / samples);
            const Eigen::Vector2d t = apply_h(Hinv, p);
            const bool inside = t.x() >= 0 && t.x() < 10 && t.y() >= 0 && t.y() < 10;
            sum += inside ? cell_dn(tag, static_cast<int>(t.x()), static_cast<int>(t.y())) : out;
          }
        }
        out = sum / (samples * samples);
      }
    }
  }
  paint_occluders(
      scene, acc, [&](const Polygon& poly, const SynthQuad& occ, int i, int j, double out) {
        double sum = 0;
        for (int sy = 0; sy < samples; ++sy)
          for (int sx = 0; sx < samples; ++sx) {
            const Eigen::Vector2d p(i - 0.5 + (sx + 0.5) / samples, j - 0.5 + (sy + 0.5) / samples);
            sum += inside_convex(poly, p) ? occ.dn : out;
          }
        return sum / (samples * samples);
      });
  return quantise(acc, scene.width, scene.height);
}

std::vector<SynthTag> make_poses(const PoseSweep& sweep, int id) {
  Uniform rnd(sweep.seed);
  std::vector<SynthTag> poses;
  const std::array<Eigen::Vector2d, 4> src = {Eigen::Vector2d(1, 9), Eigen::Vector2d(9, 9),
                                              Eigen::Vector2d(9, 1), Eigen::Vector2d(1, 1)};
  for (int k = 0; k < sweep.count; ++k) {
    const double side = rnd(sweep.min_side_px, sweep.max_side_px);
    const double angle = rnd(0.0, 2.0 * std::numbers::pi);
    // Keep the whole tag (white border included, 1.25 * side) with a margin inside the image.
    const double half = 0.5 * 1.25 * std::sqrt(2.0) * side * (1.0 + sweep.perspective_frac) + 4.0;
    const Eigen::Vector2d c(rnd(half, sweep.width - 1 - half), rnd(half, sweep.height - 1 - half));
    const Eigen::Matrix2d R = Eigen::Rotation2Dd(angle).toRotationMatrix();
    std::array<Eigen::Vector2d, 4> dst;
    for (int q = 0; q < 4; ++q) {
      const Eigen::Vector2d jitter(rnd(-1.0, 1.0), rnd(-1.0, 1.0));
      dst[q] = c + R * ((src[q] - Eigen::Vector2d(5, 5)) * (side / 8.0)) +
               jitter * (sweep.perspective_frac * side);
    }
    SynthTag tag;
    tag.id = id;
    tag.H_image_tag = homography_from_4(src, dst);
    poses.push_back(tag);
  }
  return poses;
}

void ErrorStats::add(const Eigen::Vector2d& e) {
  ++n;
  sum += e;
  sum_sq += e.cwiseAbs2();
  max_norm = std::max(max_norm, e.norm());
}

Eigen::Vector2d ErrorStats::mean() const {
  return n ? Eigen::Vector2d(sum / n) : sum;
}

Eigen::Vector2d ErrorStats::rms_axis() const {
  return n ? Eigen::Vector2d((sum_sq / n).cwiseSqrt()) : sum_sq;
}

double ErrorStats::rms() const {
  return n ? std::sqrt(sum_sq.sum() / n) : 0.0;
}

double Uniform::operator()() {
  // splitmix64
  std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  z ^= z >> 31;
  return static_cast<double>(z >> 11) * 0x1.0p-53;
}

}  // namespace sm7::vision::test_support
