#include "sim/renderer.hpp"

#include "sim/units.hpp"

#include <stdexcept>
#include <string>

namespace sm7::sim {
namespace {

std::uint8_t grey(std::uint8_t r, std::uint8_t g, std::uint8_t b) {
  return luma(r, g, b);
}

bool has_skybox(const mjModel* m) {
  for (int i = 0; i < m->ntex; ++i)
    if (m->tex_type[i] == mjTEXTURE_SKYBOX) return true;
  return false;
}

int camera_width(const World& w, int camera) {
  return w.spec().cameras.at(camera).width_px;
}
int camera_height(const World& w, int camera) {
  return w.spec().cameras.at(camera).height_px;
}

}  // namespace

Renderer::Renderer(const World& world) : world_(world), gl_(make_osmesa_context()) {
  if (static_cast<int>(world_.spec().cameras.size()) != world_.camera_count()) {
    throw std::logic_error("the scene's cameras and its spec disagree");
  }
  gl_->make_current(camera_width(world_, 0), camera_height(world_, 0));
  mjv_defaultScene(&scene_);
  mjv_defaultOption(&option_);
  mjv_defaultCamera(&camera_);
  mjr_defaultContext(&context_);
  mjv_makeScene(world_.model(), &scene_, 2000);
  mjr_makeContext(world_.model(), &context_, mjFONTSCALE_100);
  // Software rendering: no shadows or reflections (the model also asks for no shadow map).
  scene_.flags[mjRND_SHADOW] = 0;
  scene_.flags[mjRND_REFLECTION] = 0;
  scene_.flags[mjRND_SKYBOX] = has_skybox(world.model()) ? 1 : 0;  // a drawn background
  camera_.type = mjCAMERA_FIXED;
}

Renderer::~Renderer() {
  mjr_freeContext(&context_);
  mjv_freeScene(&scene_);
}

void Renderer::update_scene(int camera) {
  if (camera < 0 || camera >= world_.camera_count()) {
    throw std::out_of_range("no camera " + std::to_string(camera));
  }
  camera_.fixedcamid = camera;
  mjv_updateScene(world_.model(), const_cast<mjData*>(world_.data()), &option_, nullptr, &camera_,
                  mjCAT_ALL, &scene_);
}

void Renderer::draw(int camera, int width, int height, bool offscreen) {
  gl_->make_current(width, height);
  mjr_setBuffer(offscreen ? mjFB_OFFSCREEN : mjFB_WINDOW, &context_);
  update_scene(camera);
  mjr_render(mjrRect{0, 0, width, height}, &scene_, &context_);
  mjr_finish();
}

sm7::GrayImage Renderer::render(int camera, RenderPath path) {
  const int width = camera_width(world_, camera);
  const int height = camera_height(world_, camera);
  sm7::GrayImage image(width, height);
  if (path == RenderPath::kDirect) {
    draw(camera, width, height, false);
    const std::uint8_t* rgba = gl_->rgba();
    for (std::size_t i = 0, n = image.pixels.size(); i < n; ++i, rgba += 4) {
      image.pixels[i] = grey(rgba[0], rgba[1], rgba[2]);
    }
    return image;
  }
  draw(camera, width, height, true);
  rgb_.resize(static_cast<std::size_t>(width) * height * 3);
  mjr_readPixels(rgb_.data(), nullptr, mjrRect{0, 0, width, height}, &context_);
  // mjr_readPixels returns OpenGL's rows, bottom first.
  for (int y = 0; y < height; ++y) {
    const unsigned char* row = rgb_.data() + static_cast<std::size_t>(height - 1 - y) * width * 3;
    for (int x = 0; x < width; ++x)
      image.at(x, y) = grey(row[3 * x], row[3 * x + 1], row[3 * x + 2]);
  }
  return image;
}

bool Renderer::may_crop(int camera) const {
  return camera >= 0 && camera < world_.camera_count();  // every camera of today's scenes
}

// The region's pixels exactly as in the whole frame: the same viewport (so the same projection,
// aspect and window coordinates, float for float) drawn into a smaller colour buffer holding only
// the frame's top-left corner up to the region's far corner; GL clips away the rest. The viewport
// is moved down by the rows the buffer lacks, so that Mesa's window coordinates (counted from the
// buffer's top, as gallium counts them) are the whole frame's. A frustum of the region alone
// (mjvGLCamera's frustum_* cut to the region, drawn into a region-sized buffer) is ~4x cheaper
// but not exact: measured on 2026-12-13 over the crops of tests/sim/render_test_region.cpp, 1417
// of 18.6 million pixels differed (float rounding of the projection and of the viewport
// transform), and so did a buffer of the frame's bottom-left corner (371 pixels, by up to 15 grey
// levels: Mesa flips y with the buffer's height).
void Renderer::draw_crop(int camera, const PixelRect& rect) {
  if (!may_crop(camera)) {
    throw std::invalid_argument("Renderer::render: camera " + std::to_string(camera) +
                                " is not rendered by regions");
  }
  const int width = camera_width(world_, camera);
  const int height = camera_height(world_, camera);
  if (rect.x < 0 || rect.y < 0 || rect.width <= 0 || rect.height <= 0 ||
      rect.x + rect.width > width || rect.y + rect.height > height) {
    throw std::invalid_argument("Renderer::render: region " + std::to_string(rect.width) + "x" +
                                std::to_string(rect.height) + " at (" + std::to_string(rect.x) +
                                ", " + std::to_string(rect.y) + ") of camera " +
                                std::to_string(camera) + " is not inside its " +
                                std::to_string(width) + "x" + std::to_string(height) + " image");
  }
  const int buffer_height = rect.y + rect.height;
  gl_->make_current(rect.x + rect.width, buffer_height);
  mjr_setBuffer(mjFB_WINDOW, &context_);
  update_scene(camera);
  mjr_render(mjrRect{0, buffer_height - height, width, height}, &scene_, &context_);
  mjr_finish();
}

sm7::GrayImage Renderer::render(int camera, const PixelRect& rect) {
  draw_crop(camera, rect);
  sm7::GrayImage image(rect.width, rect.height);
  const std::size_t buffer_width = static_cast<std::size_t>(rect.x) + rect.width;
  for (int y = 0; y < rect.height; ++y) {
    const std::uint8_t* rgba = gl_->rgba() + 4 * ((rect.y + y) * buffer_width + rect.x);
    for (int x = 0; x < rect.width; ++x, rgba += 4) image.at(x, y) = grey(rgba[0], rgba[1], rgba[2]);
  }
  return image;
}

RgbImage Renderer::render_rgb(int camera) {
  RgbImage image;
  image.width = camera_width(world_, camera);
  image.height = camera_height(world_, camera);
  image.rgb.resize(static_cast<std::size_t>(image.width) * image.height * 3);
  draw(camera, image.width, image.height, false);
  const std::uint8_t* rgba = gl_->rgba();
  for (std::size_t i = 0, n = image.rgb.size() / 3; i < n; ++i, rgba += 4) {
    for (int c = 0; c < 3; ++c) image.rgb[3 * i + c] = rgba[c];
  }
  return image;
}

std::vector<int> Renderer::render_geom_ids(int camera) {
  const int width = camera_width(world_, camera);
  const int height = camera_height(world_, camera);
  const mjtByte skybox = scene_.flags[mjRND_SKYBOX];
  scene_.flags[mjRND_SEGMENT] = 1;
  scene_.flags[mjRND_IDCOLOR] = 1;
  scene_.flags[mjRND_SKYBOX] = 0;  // the background is no geom: id -1
  draw(camera, width, height, false);
  scene_.flags[mjRND_SEGMENT] = 0;
  scene_.flags[mjRND_IDCOLOR] = 0;
  scene_.flags[mjRND_SKYBOX] = skybox;
  // With mjRND_IDCOLOR each geom is drawn in the colour segid + 1 (r + 256 g + 65536 b); 0 is none.
  std::vector<int> ids(static_cast<std::size_t>(width) * height, -1);
  const std::uint8_t* rgba = gl_->rgba();
  for (std::size_t i = 0; i < ids.size(); ++i, rgba += 4) {
    const int segid = rgba[0] + 256 * rgba[1] + 65536 * rgba[2] - 1;
    if (segid >= 0 && segid < scene_.ngeom) {
      const mjvGeom& g = scene_.geoms[segid];
      ids[i] = g.objtype == mjOBJ_GEOM ? g.objid : -1;
    }
  }
  return ids;
}

std::vector<double> Renderer::render_depth_mm(int camera) {
  const int width = camera_width(world_, camera);
  const int height = camera_height(world_, camera);
  draw(camera, width, height, false);
  std::vector<float> buffer(static_cast<std::size_t>(width) * height);
  mjr_readPixels(nullptr, buffer.data(), mjrRect{0, 0, width, height}, &context_);
  // MuJoCo 2.2.2 draws with OpenGL's standard perspective projection (no reversed Z) between the
  // clipping planes znear and zfar, given as fractions of the model's extent (mjmodel.h), and
  // mjr_readPixels returns the window depth d in [0, 1]. Inverting d = (1/n - 1/z) / (1/n - 1/f)
  // gives the eye-space depth z = n f / (f - d (f - n)).
  const mjModel* m = world_.model();
  const double n = m->vis.map.znear * m->stat.extent, f = m->vis.map.zfar * m->stat.extent;
  std::vector<double> depth(buffer.size(), 0.0);
  for (int y = 0; y < height; ++y) {
    const float* row =
        buffer.data() + static_cast<std::size_t>(height - 1 - y) * width;  // GL: bottom first
    for (int x = 0; x < width; ++x) {
      const double d = row[x];
      if (d < 1.0)
        depth[static_cast<std::size_t>(y) * width + x] = m_to_mm(n * f / (f - d * (f - n)));
    }
  }
  return depth;
}

}  // namespace sm7::sim
