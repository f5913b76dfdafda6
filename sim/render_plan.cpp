#include "sim/render_plan.hpp"

#include <cmath>

#include "core/units.hpp"

namespace sm7::sim {

double focal_px_of_fovy(double fovy_deg, int height_px) {
  return 0.5 * height_px / std::tan(0.5 * deg_times_pi_over_180(fovy_deg));
}

double fovy_deg_of_focal(double fy_px, int height_px) {
  return 2.0 * std::atan(0.5 * height_px / fy_px) * kDegPerRad;
}

Intrinsics intrinsics_of(const CameraSpec& c) {
  if (c.intrinsics) return *c.intrinsics;
  const double f = focal_px_of_fovy(c.fovy_deg, c.height_px);
  return {f, f, 0.5 * (c.width_px - 1), 0.5 * (c.height_px - 1)};
}

bool lens_remapped(const CameraSpec& c, LensImage image) {
  const bool distorted = image == LensImage::kSensor && !c.distortion.is_zero();
  return distorted || (c.intrinsics && c.intrinsics->fx_px != c.intrinsics->fy_px);
}

RenderPlan render_plan(const CameraSpec& c, LensImage image) {
  RenderPlan plan;
  plan.width_px = c.width_px;
  plan.height_px = c.height_px;
  if (lens_remapped(c, image)) {
    const Distortion none;
    plan.remap =
        make_lens_remap(intrinsics_of(c), image == LensImage::kSensor ? c.distortion : none,
                        c.width_px, c.height_px, image);
    plan.width_px = plan.remap->ideal_width_px;
    plan.height_px = plan.remap->ideal_height_px;
    plan.frustum = plan.remap->ideal_frustum;
  } else if (c.intrinsics) {
    const Intrinsics& K = *c.intrinsics;
    plan.frustum = frustum_from_pixels(K.fx_px, K.cx_px, K.cy_px, c.width_px, c.height_px);
  }
  return plan;
}

}  // namespace sm7::sim
