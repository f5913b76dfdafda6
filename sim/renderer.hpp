#pragma once
// Headless rendering of a World's cameras into 8-bit monochrome images (the paper's Sony XC-ES51 is
// a monochrome CCD with 256 grey levels). One GL context per Renderer; one Renderer per thread.
//
// The project's path renders straight into the OSMesa colour buffer (the image's corner of it, when
// a larger image was drawn before: make_current) and converts it to grey while reading it from
// host memory: no multisampled framebuffer object, no resolve blit, no glReadPixels. A back end
// whose default framebuffer is not in host memory (EGL's pbuffer, sim/gl_backend.hpp) is drawn the
// same way and read back (mjr_readPixels); one with no
// default framebuffer would be drawn through MuJoCo's off-screen framebuffer object. MuJoCo's standard off-screen path (mjFB_OFFSCREEN with the model's
// multisampling, then mjr_readPixels) is kept beside it for comparison (bench/).
//
// A camera with calibrated intrinsics or lens distortion is drawn as sim/render_plan.hpp says (its
// own frustum, and for distortion or non-square pixels an ideal render remapped into the image:
// bilinear for grey and colour, nearest for segmentation and depth, which must not blend surfaces;
// for non-square pixels without distortion segmentation and depth come from a finer ideal render,
// depth as the face's plane: label_plan).
// Each call draws the sensor's image (LensImage::kSensor) or the rectified one (kRectified: the
// same K without the distortion, for a dataset's BOP files); the two differ only for a distorted
// camera.
#include <mujoco/mujoco.h>

#include <memory>
#include <vector>

#include "core/gray_image.hpp"
#include "sim/frame_memo.hpp"
#include "sim/gl_context.hpp"
#include "sim/render_plan.hpp"
#include "sim/world.hpp"

namespace sm7::sim {

enum class RenderPath { kDirect, kMujocoOffscreen };

// Luma with integer weights summing to 256 (so a grey pixel keeps its exact value): how the
// monochrome sensor sees colour, and how a colour image is turned grey for the detector.
inline std::uint8_t luma(std::uint8_t r, std::uint8_t g, std::uint8_t b) {
  return static_cast<std::uint8_t>((77 * r + 150 * g + 29 * b) >> 8);
}

// An 8-bit RGB image, row-major, row 0 at the top (core/gray_image.hpp's convention).
struct RgbImage {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;  // width * height * 3, R G B
};

class Renderer {
 public:
  explicit Renderer(const World& world);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // What a renderer derives from its world follows the world by itself (World::update says what a
  // change invalidates): every draw first uploads the world's textures again when their pixels
  // changed since the last upload (World::texture_revision), forgetting the kept frames drawn with
  // the old ones, and uses each camera's render plan kept with the camera values it was made from
  // (sim/render_plan.hpp: PlanInputs), made again when they differ.

  // From now on render(camera) keeps its grey frames of the sensor's image, up to capacity_bytes,
  // and gives a frame of a scene and a plan equal in every value to one already drawn without
  // drawing it again: the same pixels (sim/frame_memo.hpp). Off by default.
  void keep_frames(std::size_t capacity_bytes);
  // The frames kept, or null when keep_frames was not called.
  const FrameMemo* frame_memo() const { return memo_.get(); }

  // The world's current state (call World::forward() after moving things by hand) seen by camera.
  // RenderPath::kMujocoOffscreen draws cameras without a remap only (std::logic_error otherwise).
  sm7::GrayImage render(int camera, RenderPath path = RenderPath::kDirect,
                        LensImage image = LensImage::kSensor);

  // The same scene in colour (the direct path), for colour datasets.
  RgbImage render_rgb(int camera, LensImage image = LensImage::kSensor);

  // Segmentation: per pixel the geom id drawn there (−1 for background), row 0 at the top.
  std::vector<int> render_geom_ids(int camera, LensImage image = LensImage::kSensor);

  // The same segmentation with geom alone drawn (every other geom left out of the scene): its whole
  // silhouette (amodal), whatever covers it in the full scene; geom or −1 per pixel.
  std::vector<int> render_geom_alone(int camera, int geom, LensImage image = LensImage::kSensor);

  // Depth: per pixel the Z coordinate in the camera frame (OpenCV's, z forward) of the surface drawn
  // there, in mm, from MuJoCo's depth buffer; 0 where nothing is drawn (the far plane). Row 0 at the
  // top. Not the ray's length.
  std::vector<double> render_depth_mm(int camera, LensImage image = LensImage::kSensor);

 private:
  void update_scene(int camera);
  // Makes the context current with a colour buffer at least width x height: the largest asked for
  // so far, of which a draw fills the top left corner (drawn_). The buffer never shrinks: each
  // change of its size left GL buffers behind (Debian 12's Mesa 22.3, in OSMesaMakeCurrent), so
  // cameras of different sizes drawn in turn grew the process by megabytes a draw, without bound.
  void make_current(int width, int height);
  // Draws the plan's viewport of camera (its frustum when it has one): prepare(), then draw_prepared().
  void draw(int camera, const RenderPlan& plan, bool offscreen);
  // The scene of camera as the plan draws it (mjv_updateScene, the plan's frustum; only geom_alone_
  // when it is set, by render_geom_alone).
  void prepare(int camera, const RenderPlan& plan);
  // Draws the scene prepare() made.
  void draw_prepared(const RenderPlan& plan, bool offscreen);
  // Every draw starts here: the world's textures uploaded when they changed (upload_textures), and
  // the camera's plan for the image asked for, kept with its inputs (its remap maps are made again
  // only when the camera's values change).
  // labels: the plan of segmentation and depth (label_plan), else of grey and colour.
  const RenderPlan& ready(int camera, LensImage image, bool labels = false);
  // The ideal image's segmentation as the plan draws it (before any remap): per pixel the geom id
  // drawn there (−1 for background), row 0 at the top.
  std::vector<int> ideal_geom_ids(int camera, const RenderPlan& plan);
  // Uploads the world's textures again and forgets the frames kept, drawn with the old ones.
  void upload_textures();
  // The frame draw() made, RGBA with row 0 at the top: the back end's own buffer in host memory
  // (OSMesa; its rows copied into rgba_ when the buffer is wider), else read back into rgba_ (EGL).
  const std::uint8_t* frame_rgba(int width, int height);

  const World& world_;
  std::unique_ptr<GlContext> gl_;
  mjvScene scene_;
  mjvOption option_;
  mjvCamera camera_;
  mjrContext context_;
  std::vector<unsigned char> rgb_;  // scratch for the off-screen path
  std::vector<std::uint8_t> rgba_;  // scratch for frame_rgba
  struct KeptPlan {
    PlanInputs inputs;  // what plan was made from
    RenderPlan plan;
  };
  std::vector<std::optional<KeptPlan>> plans_[2];        // per LensImage, per camera
  std::vector<std::optional<KeptPlan>> label_plans_[2];  // the same, of label_plan
  std::uint64_t texture_revision_ = 0;                   // of the textures uploaded last
  std::unique_ptr<FrameMemo> memo_;                      // keep_frames
  int buffer_width_ = 0, buffer_height_ = 0;             // of the context's buffer (make_current)
  mjrRect drawn_{0, 0, 0, 0};                            // what the last draw filled, GL's rows
  int geom_alone_ = -1;                                  // render_geom_alone's geom while it draws
};

}  // namespace sm7::sim
