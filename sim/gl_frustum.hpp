#pragma once
// MuJoCo's perspective frustum of a camera's full frame: the values of mjvGLCamera's
// frustum_center, frustum_bottom and frustum_top (mjvisualize.h), here divided by frustum_near, so
// they are normalized image coordinates with OpenGL's y up. mjr_render sets left and right from the
// viewport's aspect (centre ± width / height × (top − bottom) / 2), so a frustum drawn on a viewport
// of W × H pixels has square pixels of (top − bottom) / H each: non-square pixels are rendered by
// sim/lens_distortion.hpp's remap instead.
#include <mujoco/mujoco.h>

namespace sm7::sim {

struct GlFrustum {
  double center = 0.0, bottom = 0.0, top = 0.0;
};

// MuJoCo's own frustum of a camera of vertical field of view fovy_deg: centred, ±tan(fovy / 2).
GlFrustum frustum_from_fovy(double fovy_deg);

// The frustum of a width_px × height_px viewport of square pixels of focal length focal_px whose
// principal point is at (cx_px, cy_px) (pixel centres at integers, core/gray_image.hpp).
GlFrustum frustum_from_pixels(double focal_px, double cx_px, double cy_px, int width_px,
                              int height_px);

// Writes the frustum into the scene's cameras (both eyes: mono rendering averages them), after
// mjv_updateScene.
void apply_frustum(const GlFrustum& f, mjvScene& scene);

}  // namespace sm7::sim
