#pragma once
// How the renderer draws one camera's image (the one place that decides it):
// - a fovy_deg camera without distortion: MuJoCo's own frustum on a viewport of the image's size;
// - calibrated intrinsics with square pixels (fx = fy) and no distortion: the frustum of K
//   (sim/gl_frustum.hpp) on a viewport of the image's size, an off-centre principal point exactly;
// - otherwise (distortion, or fx ≠ fy, which MuJoCo's aspect-bound frustum cannot draw): an ideal
//   pinhole image of square pixels over the region the image's pixels come from, remapped into the
//   image (sim/lens_distortion.hpp).
// A camera with a remap is always rendered as a full frame: a rectangle of its image is no
// rectangle of the ideal one (lens_remapped()).
//
// A plan is a function of its PlanInputs alone (render_plan reads nothing else), so whoever keeps a
// plan keeps it with the inputs it was made from and makes it again when they differ (Renderer).
#include <optional>

#include "sim/gl_frustum.hpp"
#include "sim/lens_distortion.hpp"
#include "sim/scene_spec.hpp"

namespace sm7::sim {

struct RenderPlan {
  int width_px = 0, height_px = 0;   // the viewport MuJoCo draws
  std::optional<GlFrustum> frustum;  // nullopt: MuJoCo's own (fovy_deg)
  std::optional<LensRemap> remap;    // nullopt: the viewport is the image
  // label_plan's fine remap: segmentation nearest through the maps, depth plane-consistent (below).
  bool fine_labels = false;
};

// A fovy_deg camera's focal length: MuJoCo's perspective frustum spans fovy vertically over the
// image's height with square pixels, f = (h / 2) / tan(fovy / 2) px. The one home of the rule (the
// renderer's intrinsics, the ground truth's, a calibrated camera's MJCF fovy); fovy_deg_of_focal is
// its inverse.
double focal_px_of_fovy(double fovy_deg, int height_px);
double fovy_deg_of_focal(double fy_px, int height_px);

// Every value of a camera, and the image asked for, that its render plan is made from.
struct PlanInputs {
  int width_px = 0, height_px = 0;
  double fovy_deg = 0.0;
  std::optional<Intrinsics> intrinsics;
  Distortion distortion;
  LensImage image = LensImage::kSensor;
  bool operator==(const PlanInputs&) const = default;
};
PlanInputs plan_inputs(const CameraSpec& camera, LensImage image = LensImage::kSensor);

// The camera's intrinsics: its calibrated ones, or those of fovy_deg (square pixels, the principal
// point at the image's centre ((w − 1) / 2, (h − 1) / 2)).
Intrinsics intrinsics_of(const CameraSpec& camera);

// Whether the camera's image is a remap of an ideal render (then always a full frame).
bool lens_remapped(const CameraSpec& camera, LensImage image = LensImage::kSensor);

RenderPlan render_plan(const PlanInputs& inputs);
inline RenderPlan render_plan(const CameraSpec& camera, LensImage image = LensImage::kSensor) {
  return render_plan(plan_inputs(camera, image));
}

// How segmentation and depth are drawn: as render_plan, but for the one case a remap is affine (fx ≠
// fy and no distortion in the image asked for: an undistorted camera of non-square pixels, or a
// distorted one's rectified view). MuJoCo 2.2.2 cannot draw non-square pixels (its mjr_render sets
// the frustum's width from the viewport's aspect and mjr_lookAt normalizes the camera's axes), and a
// nearest resample of render_plan's ideal image is off by up to half a pixel (its centres fall
// between the image's), which moves a mask's edges and a depth along a tilted face. So the ideal
// image is drawn kLabelSupersample times finer (sim/lens_distortion.hpp, make_label_remap): along the
// larger focal length's axis its centres include the image's, along the other the nearest is within
// 0.5 / kLabelSupersample px (0.1 px), and a mask's edges are that exact. Depth is then no nearest
// sample but the face's own: the window depth is affine in 1 / z, and 1 / z of a plane is affine in
// the pixel, so the first-order expansion of the window depth about the nearest ideal pixel, with
// slopes from that pixel's neighbours of the same geom (never blending two geoms; the smaller of two
// one-sided slopes of one sign, none where they disagree, so that a fold or a geom's own occlusion
// is not smeared), gives the face's depth at the image pixel's own ray (exactly for a plane).
// Finer no longer fitting the renderer's pixel budget (sim/scene_spec.hpp), the largest factor that
// does (at least 1). Every other plan is render_plan's (nearest for a distorted sensor's image).
inline constexpr int kLabelSupersample = 5;
RenderPlan label_plan(const PlanInputs& inputs);

}  // namespace sm7::sim
