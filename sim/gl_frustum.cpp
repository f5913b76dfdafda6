#include "sim/gl_frustum.hpp"

#include <cmath>

#include "core/units.hpp"

namespace sm7::sim {

GlFrustum frustum_from_fovy(double fovy_deg) {
  const double t = std::tan(0.5 * deg_times_pi_over_180(fovy_deg));
  return {0.0, -t, t};
}

GlFrustum frustum_from_pixels(double focal_px, double cx_px, double cy_px, int width_px,
                              int height_px) {
  // The image's edges are half a pixel beyond the outer pixel centres; OpenGL's y is the image's −y.
  const double left = (-0.5 - cx_px) / focal_px, right = (width_px - 0.5 - cx_px) / focal_px;
  const double top = (0.5 + cy_px) / focal_px, bottom = -(height_px - 0.5 - cy_px) / focal_px;
  return {0.5 * (left + right), bottom, top};
}

void apply_frustum(const GlFrustum& f, mjvScene& scene) {
  for (mjvGLCamera& cam : scene.camera) {
    const double n = cam.frustum_near;
    cam.frustum_center = static_cast<float>(f.center * n);
    cam.frustum_bottom = static_cast<float>(f.bottom * n);
    cam.frustum_top = static_cast<float>(f.top * n);
  }
}

}  // namespace sm7::sim
