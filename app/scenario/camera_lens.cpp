#include "app/scenario/camera_lens.hpp"

#include <cmath>
#include <string>
#include <utility>

#include "app/infra/format.hpp"
#include "core/units.hpp"
#include "sim/lens_distortion.hpp"
#include "sim/render_plan.hpp"

namespace sm7::app {
namespace {

// Non-square pixels up to this ratio fx / fy (either way): the ideal render has square pixels of
// the larger focal length, so its size grows with the ratio (sim/lens_distortion.hpp).
constexpr double kMaxPixelAspect = 2.0;
constexpr double kMaxFocalPx = 1e6;
// The widest field of view a camera may have, in degrees, whether fovy_deg or intrinsics state it:
// a pinhole sees less than a half-space, and toward 180 degrees its focal length goes to 0 and the
// scene shrinks into a few pixels (fx = fy = 0.01 px drew nothing the ground truth called visible).
constexpr double kMaxFieldOfViewDeg = 179.0;
// Bounds of each coefficient; sim::lens_problem refuses what folds within them.
constexpr double kMaxRadialCoefficient = 100.0;
constexpr double kMaxTangentialCoefficient = 1.0;

// The field of view across the image along one axis, in degrees: from the principal point c to the
// image's two edges (pixel centres at integers, so the edges at -0.5 and n - 0.5), focal length f.
double field_of_view_deg(double f_px, double c_px, int n_px) {
  return (std::atan((c_px + 0.5) / f_px) + std::atan((n_px - 0.5 - c_px) / f_px)) * kDegPerRad;
}

sim::Intrinsics read_intrinsics(const YamlValue& v, const sim::CameraSpec& c) {
  if (!v.is_map()) v.fail("a map {fx_px, fy_px, cx_px, cy_px}");
  sim::Intrinsics K;
  K.fx_px = v.at("fx_px").number_in(0.0, kMaxFocalPx, true, false, "pixels");
  K.fy_px = v.at("fy_px").number_in(0.0, kMaxFocalPx, true, false, "pixels");
  // The principal point inside the image (pixel centres at integers: core/gray_image.hpp).
  K.cx_px = v.at("cx_px").number_in(-0.5, c.width_px - 0.5, false, false, "pixels");
  K.cy_px = v.at("cy_px").number_in(-0.5, c.height_px - 0.5, false, false, "pixels");
  for (const auto& [key, fov] :
       {std::pair{"fx_px", field_of_view_deg(K.fx_px, K.cx_px, c.width_px)},
        std::pair{"fy_px", field_of_view_deg(K.fy_px, K.cy_px, c.height_px)}}) {
    if (fov > kMaxFieldOfViewDeg) {
      v.at(key).fail("a focal length giving camera '" + c.name + "' a field of view of at most " +
                     std::to_string(static_cast<int>(kMaxFieldOfViewDeg)) +
                     " degrees across its image (this one's is " + fixed(fov, 3) + ")");
    }
  }
  const double aspect = K.fx_px / K.fy_px;
  if (aspect > kMaxPixelAspect || aspect < 1.0 / kMaxPixelAspect) {
    v.at("fx_px").fail(
        "fx_px / fy_px in [0.5, 2] (pixels at most twice as wide as tall or tall "
        "as wide)");
  }
  v.expect_no_other_keys();
  return K;
}

sim::Distortion read_distortion(const YamlValue& v) {
  if (!v.is_map()) v.fail("a map {k1, k2, p1, p2, k3} (each optional, default 0)");
  sim::Distortion d;
  const auto coefficient = [&](const char* key, double& out, double bound) {
    if (const auto x = v.find(key)) out = x->number_in(-bound, bound, false, false, "");
  };
  coefficient("k1", d.k1, kMaxRadialCoefficient);
  coefficient("k2", d.k2, kMaxRadialCoefficient);
  coefficient("p1", d.p1, kMaxTangentialCoefficient);
  coefficient("p2", d.p2, kMaxTangentialCoefficient);
  coefficient("k3", d.k3, kMaxRadialCoefficient);
  v.expect_no_other_keys();
  return d;
}

}  // namespace

void read_camera_lens(const YamlValue& v, sim::CameraSpec& c) {
  const auto fovy = v.find("fovy_deg");
  const auto intrinsics = v.find("intrinsics");
  if (fovy && intrinsics) intrinsics->fail("either fovy_deg or intrinsics, not both");
  if (!fovy && !intrinsics) {
    v.fail("a camera with fovy_deg (degrees) or intrinsics {fx_px, fy_px, cx_px, cy_px}");
  }
  if (fovy) {
    c.fovy_deg = fovy->number_in(0.0, kMaxFieldOfViewDeg, true, false, "degrees");
  } else {
    c.intrinsics = read_intrinsics(*intrinsics, c);
    // The vertical field of view of fy: the MJCF camera's fovy (the methods never read it).
    c.fovy_deg = sim::fovy_deg_of_focal(c.intrinsics->fy_px, c.height_px);
  }
  if (const auto d = v.find("distortion")) {
    c.distortion = read_distortion(*d);
    if (const auto problem =
            sim::lens_problem(sim::intrinsics_of(c), c.distortion, c.width_px, c.height_px)) {
      d->fail(*problem);
    }
  }
  if (c.intrinsics && c.distortion.is_zero() && sim::lens_remapped(c)) {
    // Non-square pixels without distortion: the ideal render must fit the budget too.
    if (const auto problem =
            sim::lens_problem(*c.intrinsics, c.distortion, c.width_px, c.height_px)) {
      intrinsics->fail(*problem);
    }
  }
}

}  // namespace sm7::app
