#include "sim/render_plan.hpp"

#include <cmath>

#include "core/units.hpp"

namespace sm7::sim {
namespace {

Intrinsics intrinsics_of(const PlanInputs& in) {
  if (in.intrinsics) return *in.intrinsics;
  const double f = focal_px_of_fovy(in.fovy_deg, in.height_px);
  return {f, f, 0.5 * (in.width_px - 1), 0.5 * (in.height_px - 1)};
}

bool lens_remapped(const PlanInputs& in) {
  const bool distorted = in.image == LensImage::kSensor && !in.distortion.is_zero();
  return distorted || (in.intrinsics && in.intrinsics->fx_px != in.intrinsics->fy_px);
}

}  // namespace

PlanInputs plan_inputs(const CameraSpec& c, LensImage image) {
  return {c.width_px, c.height_px, c.fovy_deg, c.intrinsics, c.distortion, image};
}

double focal_px_of_fovy(double fovy_deg, int height_px) {
  return 0.5 * height_px / std::tan(0.5 * deg_times_pi_over_180(fovy_deg));
}

double fovy_deg_of_focal(double fy_px, int height_px) {
  return 2.0 * std::atan(0.5 * height_px / fy_px) * kDegPerRad;
}

Intrinsics intrinsics_of(const CameraSpec& c) {
  return intrinsics_of(plan_inputs(c));
}

bool lens_remapped(const CameraSpec& c, LensImage image) {
  return lens_remapped(plan_inputs(c, image));
}

RenderPlan render_plan(const PlanInputs& in) {
  RenderPlan plan;
  plan.width_px = in.width_px;
  plan.height_px = in.height_px;
  if (lens_remapped(in)) {
    const Distortion none;
    plan.remap =
        make_lens_remap(intrinsics_of(in), in.image == LensImage::kSensor ? in.distortion : none,
                        in.width_px, in.height_px, in.image);
    plan.width_px = plan.remap->ideal_width_px;
    plan.height_px = plan.remap->ideal_height_px;
    plan.frustum = plan.remap->ideal_frustum;
  } else if (in.intrinsics) {
    const Intrinsics& K = *in.intrinsics;
    plan.frustum = frustum_from_pixels(K.fx_px, K.cx_px, K.cy_px, in.width_px, in.height_px);
  }
  return plan;
}

RenderPlan label_plan(const PlanInputs& in) {
  const bool distorted = in.image == LensImage::kSensor && !in.distortion.is_zero();
  if (distorted || !lens_remapped(in)) return render_plan(in);
  const Intrinsics K = intrinsics_of(in);
  RenderPlan plan;
  for (int scale = kLabelSupersample;; --scale) {
    LensRemap r = make_label_remap(K, in.width_px, in.height_px, scale);
    const bool fits = r.ideal_width_px <= kMaxImageSidePx && r.ideal_height_px <= kMaxImageSidePx &&
                      static_cast<long>(r.ideal_width_px) * r.ideal_height_px <= kMaxImagePixels;
    if (fits || scale == 1) {
      plan.width_px = r.ideal_width_px;
      plan.height_px = r.ideal_height_px;
      plan.frustum = r.ideal_frustum;
      plan.remap = std::move(r);
      plan.fine_labels = true;
      return plan;
    }
  }
}

}  // namespace sm7::sim
