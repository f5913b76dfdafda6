#pragma once
// Headless rendering of a World's cameras into 8-bit monochrome images (the paper's Sony XC-ES51 is
// a monochrome CCD with 256 grey levels). One GL context per Renderer; one Renderer per thread.
//
// The project's path renders straight into the OSMesa colour buffer at the camera's resolution and
// converts it to grey while reading it from host memory: no multisampled framebuffer object, no
// resolve blit, no glReadPixels. MuJoCo's standard off-screen path (mjFB_OFFSCREEN with the model's
// multisampling, then mjr_readPixels) is kept beside it for comparison (bench/).
#include <mujoco/mujoco.h>

#include <memory>
#include <vector>

#include "core/gray_image.hpp"
#include "core/pixel_rect.hpp"
#include "sim/gl_context.hpp"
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

  // The world's current state (call World::forward() after moving things by hand) seen by camera.
  sm7::GrayImage render(int camera, RenderPath path = RenderPath::kDirect);

  // Only the pixels `rect` of camera's image (rect in full-image pixels, inside the image, and
  // may_crop(camera)): a rect.width x rect.height image whose pixel (x, y) is exactly the whole
  // frame's (rect.x + x, rect.y + y) (tests/sim/render_test_region.cpp). Its cost grows with the
  // frame's top-left corner up to the region's far corner (renderer.cpp says why).
  sm7::GrayImage render(int camera, const sm7::PixelRect& rect);

  // Whether render(camera, rect) may stand in for the whole frame's pixels of rect for this camera:
  // the one place that decides which cameras are rendered by regions (today every camera).
  bool may_crop(int camera) const;

  // The same scene in colour (the direct path), for colour datasets.
  RgbImage render_rgb(int camera);

  // Segmentation: per pixel the geom id drawn there (−1 for background), row 0 at the top.
  std::vector<int> render_geom_ids(int camera);

  // Depth: per pixel the Z coordinate in the camera frame (OpenCV's, z forward) of the surface drawn
  // there, in mm, from MuJoCo's depth buffer; 0 where nothing is drawn (the far plane). Row 0 at the
  // top. Not the ray's length.
  std::vector<double> render_depth_mm(int camera);

 private:
  void update_scene(int camera);
  void draw(int camera, int width, int height, bool offscreen);
  void draw_crop(int camera, const sm7::PixelRect& rect);

  const World& world_;
  std::unique_ptr<GlContext> gl_;
  mjvScene scene_;
  mjvOption option_;
  mjvCamera camera_;
  mjrContext context_;
  std::vector<unsigned char> rgb_;  // scratch for the off-screen path
};

}  // namespace sm7::sim
