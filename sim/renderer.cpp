#include "sim/renderer.hpp"

#include "sim/gl_backend.hpp"
#include "sim/units.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace sm7::sim {
namespace {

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

// The lens's image from the ideal render (type: one OpenCV type for both, rows of width × elements).
// Bilinear interpolation (cv::INTER_LINEAR, weights in steps of 1/32 pixel) keeps an edge's sub-pixel
// position for the detector; nearest (cv::INTER_NEAREST) keeps segment ids and depths unblended.
template <typename T>
std::vector<T> remapped(std::vector<T>& ideal, const RenderPlan& plan, const LensRemap& r, int type,
                        int interpolation, double border) {
  const int width = r.map_x.cols, height = r.map_x.rows;
  const std::size_t channels =
      ideal.size() / (static_cast<std::size_t>(plan.width_px) * plan.height_px);
  std::vector<T> out(static_cast<std::size_t>(width) * height * channels);
  const cv::Mat src(plan.height_px, plan.width_px, type, ideal.data());
  cv::Mat dst(height, width, type, out.data());
  cv::remap(src, dst, r.map_x, r.map_y, interpolation, cv::BORDER_CONSTANT,
            cv::Scalar::all(border));
  return out;
}

// The nearest ideal pixel of each image pixel (rounded as cv::remap's INTER_NEAREST rounds), or
// -1 outside the ideal image.
std::ptrdiff_t nearest_index(const RenderPlan& p, int u, int v) {
  const long i = std::lrint(p.remap->map_x.at<float>(v, u));
  const long j = std::lrint(p.remap->map_y.at<float>(v, u));
  if (i < 0 || j < 0 || i >= p.width_px || j >= p.height_px) return -1;
  return static_cast<std::ptrdiff_t>(j) * p.width_px + i;
}

// label_plan's segmentation: the ideal image's ids at each image pixel's nearest ideal pixel.
std::vector<int> nearest(const std::vector<int>& ideal, const RenderPlan& p) {
  const int width = p.remap->map_x.cols, height = p.remap->map_x.rows;
  std::vector<int> out(static_cast<std::size_t>(width) * height, -1);
  for (int v = 0; v < height; ++v)
    for (int u = 0; u < width; ++u)
      if (const std::ptrdiff_t k = nearest_index(p, u, v); k >= 0)
        out[static_cast<std::size_t>(v) * width + u] = ideal[k];
  return out;
}

// label_plan's depth (sim/render_plan.hpp says why): the window depth of the nearest ideal pixel
// carried to the image pixel's own ray along its geom's face, d + (x - i) dd/di + (y - j) dd/dj;
// window (OpenGL's rows, bottom first) and ids are the ideal image's, depth_of turns a window depth
// into mm (0 for none).
template <typename DepthOf>
std::vector<double> plane_depth(const std::vector<float>& window, const std::vector<int>& ids,
                                const RenderPlan& p, const DepthOf& depth_of) {
  const int w = p.width_px, h = p.height_px;
  const auto d_at = [&](int i, int j) -> double {
    return window[static_cast<std::size_t>(h - 1 - j) * w + i];
  };
  const auto id_at = [&](int i, int j) {
    return i < 0 || j < 0 || i >= w || j >= h ? -2 : ids[static_cast<std::size_t>(j) * w + i];
  };
  // The slope of d along (di, dj) at (i, j) from the neighbours of the same geom: one side's when
  // only one is, the smaller of the two when they agree in sign, none when they do not.
  const auto slope = [&](int i, int j, int di, int dj) {
    const int id = id_at(i, j);
    const bool ahead = id_at(i + di, j + dj) == id, behind = id_at(i - di, j - dj) == id;
    const double a = ahead ? d_at(i + di, j + dj) - d_at(i, j) : 0.0;
    const double b = behind ? d_at(i, j) - d_at(i - di, j - dj) : 0.0;
    if (ahead && behind) return (a > 0.0) == (b > 0.0) ? (std::abs(a) < std::abs(b) ? a : b) : 0.0;
    return ahead ? a : b;
  };
  const int width = p.remap->map_x.cols, height = p.remap->map_x.rows;
  std::vector<double> out(static_cast<std::size_t>(width) * height, 0.0);
  for (int v = 0; v < height; ++v) {
    for (int u = 0; u < width; ++u) {
      const std::ptrdiff_t k = nearest_index(p, u, v);
      if (k < 0) continue;
      const int i = static_cast<int>(k % w), j = static_cast<int>(k / w);
      double d = d_at(i, j);
      if (ids[k] >= 0 && d < 1.0)
        d += (double{p.remap->map_x.at<float>(v, u)} - i) * slope(i, j, 1, 0) +
             (double{p.remap->map_y.at<float>(v, u)} - j) * slope(i, j, 0, 1);
      out[static_cast<std::size_t>(v) * width + u] = depth_of(std::min(d, 1.0));
    }
  }
  return out;
}

}  // namespace

Renderer::Renderer(const World& world) : world_(world), gl_(make_gl_context()) {
  if (static_cast<int>(world_.spec().cameras.size()) != world_.camera_count()) {
    throw std::logic_error("the scene's cameras and its spec disagree");
  }
  make_current(camera_width(world_, 0), camera_height(world_, 0));
  record_gl_renderer(gl_->renderer());  // what rendered, for provenance.json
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
  texture_revision_ = world_.texture_revision();  // mjr_makeContext uploaded them
}

Renderer::~Renderer() {
  // MuJoCo frees the GL objects of whichever context is current: make it this renderer's own, or
  // another renderer of the process (a dataset worker keeps several) would lose its textures and
  // buffers, whose names are the same small numbers in every context.
  try {
    make_current(camera_width(world_, 0), camera_height(world_, 0));
  } catch (...) {
  }
  mjr_freeContext(&context_);
  mjv_freeScene(&scene_);
}

void Renderer::make_current(int width, int height) {
  buffer_width_ = std::max(buffer_width_, width);
  buffer_height_ = std::max(buffer_height_, height);
  gl_->make_current(buffer_width_, buffer_height_);
}

void Renderer::upload_textures() {
  make_current(camera_width(world_, 0), camera_height(world_, 0));
  for (int i = 0; i < world_.model()->ntex; ++i) mjr_uploadTexture(world_.model(), &context_, i);
  texture_revision_ = world_.texture_revision();
  if (memo_) memo_->clear();
}

void Renderer::keep_frames(std::size_t capacity_bytes) {
  memo_ = std::make_unique<FrameMemo>(capacity_bytes);
}

void Renderer::update_scene(int camera) {
  if (camera < 0 || camera >= world_.camera_count()) {
    throw std::out_of_range("no camera " + std::to_string(camera));
  }
  camera_.fixedcamid = camera;
  mjv_updateScene(world_.model(), const_cast<mjData*>(world_.data()), &option_, nullptr, &camera_,
                  mjCAT_ALL, &scene_);
}

const RenderPlan& Renderer::ready(int camera, LensImage image, bool labels) {
  if (camera < 0 || camera >= world_.camera_count()) {
    throw std::out_of_range("no camera " + std::to_string(camera));
  }
  if (texture_revision_ != world_.texture_revision()) upload_textures();
  auto& plans = (labels ? label_plans_ : plans_)[image == LensImage::kSensor ? 0 : 1];
  plans.resize(world_.camera_count());
  const PlanInputs inputs = plan_inputs(world_.spec().cameras[camera], image);
  if (!plans[camera] || !(plans[camera]->inputs == inputs))
    plans[camera] = KeptPlan{inputs, labels ? label_plan(inputs) : render_plan(inputs)};
  return plans[camera]->plan;
}

void Renderer::prepare(int camera, const RenderPlan& p) {
  update_scene(camera);
  if (geom_alone_ >= 0) {  // keep its scene geoms only, each with its new index as segid
    int kept = 0;
    for (int i = 0; i < scene_.ngeom; ++i) {
      const mjvGeom& g = scene_.geoms[i];
      if (g.objtype != mjOBJ_GEOM || g.objid != geom_alone_) continue;
      scene_.geoms[kept] = g;
      scene_.geoms[kept].segid = kept;
      ++kept;
    }
    scene_.ngeom = kept;
  }
  if (p.frustum) apply_frustum(*p.frustum, scene_);
}

void Renderer::draw_prepared(const RenderPlan& p, bool offscreen) {
  make_current(p.width_px, p.height_px);
  offscreen = offscreen || !gl_->default_framebuffer();
  mjr_setBuffer(offscreen ? mjFB_OFFSCREEN : mjFB_WINDOW, &context_);
  // In the default framebuffer the top left corner: OpenGL's y from the bottom, the window's rows
  // from the top (Mesa flips them), so a draw there is the same rasterization as in a buffer of
  // its own size, to the bit (a bottom corner is not: its rows round differently).
  drawn_ = {0, offscreen ? 0 : buffer_height_ - p.height_px, p.width_px, p.height_px};
  mjr_render(drawn_, &scene_, &context_);
  mjr_finish();
}

void Renderer::draw(int camera, const RenderPlan& p, bool offscreen) {
  prepare(camera, p);
  draw_prepared(p, offscreen);
}

const std::uint8_t* Renderer::frame_rgba(int width, int height) {
  if (gl_->host_framebuffer()) {  // draw() used the default framebuffer
    // The drawn rectangle is the buffer's top left corner: its first `height` rows, row 0 at the top.
    const std::uint8_t* buffer = gl_->rgba();
    if (width == buffer_width_) return buffer;
    const std::size_t row = static_cast<std::size_t>(width) * 4;
    rgba_.resize(row * height);
    for (int y = 0; y < height; ++y)
      std::copy_n(buffer + static_cast<std::size_t>(y) * buffer_width_ * 4, row,
                  rgba_.data() + row * y);
    return rgba_.data();
  }
  rgb_.resize(static_cast<std::size_t>(width) * height * 3);
  mjr_readPixels(rgb_.data(), nullptr, drawn_, &context_);
  rgba_.resize(static_cast<std::size_t>(width) * height * 4);
  for (int y = 0; y < height; ++y) {  // mjr_readPixels returns OpenGL's rows, bottom first
    const unsigned char* in = rgb_.data() + static_cast<std::size_t>(height - 1 - y) * width * 3;
    std::uint8_t* out = rgba_.data() + static_cast<std::size_t>(y) * width * 4;
    for (int x = 0; x < width; ++x, in += 3, out += 4) {
      out[0] = in[0];
      out[1] = in[1];
      out[2] = in[2];
      out[3] = 255;
    }
  }
  return rgba_.data();
}

sm7::GrayImage Renderer::render(int camera, RenderPath path, LensImage lens_image) {
  const RenderPlan& p = ready(camera, lens_image);
  const int width = p.width_px;
  const int height = p.height_px;
  const auto lens = [&](sm7::GrayImage& ideal) {
    if (!p.remap) return std::move(ideal);
    sm7::GrayImage out;
    out.width = camera_width(world_, camera), out.height = camera_height(world_, camera);
    out.pixels = remapped(ideal.pixels, p, *p.remap, CV_8UC1, cv::INTER_LINEAR, 0.0);
    return out;
  };
  if (path == RenderPath::kDirect) {
    prepare(camera, p);
    // Kept: the sensor's images (the memo's key names the camera, not the image asked for).
    const bool keep = memo_ && lens_image == LensImage::kSensor;
    std::string key;
    if (keep) {
      key = FrameMemo::key(camera, plans_[0][camera]->inputs, scene_);
      if (const sm7::GrayImage* kept = memo_->find(key)) return *kept;
    }
    draw_prepared(p, false);
    sm7::GrayImage image(width, height);  // after the memo: a kept frame needs no new buffer
    const std::uint8_t* rgba = frame_rgba(width, height);
    for (std::size_t i = 0, n = image.pixels.size(); i < n; ++i, rgba += 4) {
      image.pixels[i] = luma(rgba[0], rgba[1], rgba[2]);
    }
    sm7::GrayImage frame = lens(image);
    if (keep) memo_->insert(std::move(key), frame);
    return frame;
  }
  // The off-screen buffer is the images' size (scene.xml's offwidth, offheight), not an ideal one.
  if (p.remap)
    throw std::logic_error("the off-screen path draws no lens camera (sim/render_plan.hpp)");
  draw(camera, p, true);
  sm7::GrayImage image(width, height);
  rgb_.resize(static_cast<std::size_t>(width) * height * 3);
  mjr_readPixels(rgb_.data(), nullptr, drawn_, &context_);
  // mjr_readPixels returns OpenGL's rows, bottom first.
  for (int y = 0; y < height; ++y) {
    const unsigned char* row = rgb_.data() + static_cast<std::size_t>(height - 1 - y) * width * 3;
    for (int x = 0; x < width; ++x)
      image.at(x, y) = luma(row[3 * x], row[3 * x + 1], row[3 * x + 2]);
  }
  return lens(image);
}

RgbImage Renderer::render_rgb(int camera, LensImage lens_image) {
  const RenderPlan& p = ready(camera, lens_image);
  RgbImage image;
  image.width = p.width_px;
  image.height = p.height_px;
  image.rgb.resize(static_cast<std::size_t>(image.width) * image.height * 3);
  draw(camera, p, false);
  const std::uint8_t* rgba = frame_rgba(image.width, image.height);
  for (std::size_t i = 0, n = image.rgb.size() / 3; i < n; ++i, rgba += 4) {
    for (int c = 0; c < 3; ++c) image.rgb[3 * i + c] = rgba[c];
  }
  if (p.remap) {
    image.rgb = remapped(image.rgb, p, *p.remap, CV_8UC3, cv::INTER_LINEAR, 0.0);
    image.width = camera_width(world_, camera), image.height = camera_height(world_, camera);
  }
  return image;
}

std::vector<int> Renderer::ideal_geom_ids(int camera, const RenderPlan& p) {
  const mjtByte skybox = scene_.flags[mjRND_SKYBOX];
  scene_.flags[mjRND_SEGMENT] = 1;
  scene_.flags[mjRND_IDCOLOR] = 1;
  scene_.flags[mjRND_SKYBOX] = 0;  // the background is no geom: id -1
  draw(camera, p, false);
  scene_.flags[mjRND_SEGMENT] = 0;
  scene_.flags[mjRND_IDCOLOR] = 0;
  scene_.flags[mjRND_SKYBOX] = skybox;
  // With mjRND_IDCOLOR each geom is drawn in the colour segid + 1 (r + 256 g + 65536 b); 0 is none.
  std::vector<int> ids(static_cast<std::size_t>(p.width_px) * p.height_px, -1);
  const std::uint8_t* rgba = frame_rgba(p.width_px, p.height_px);
  for (std::size_t i = 0; i < ids.size(); ++i, rgba += 4) {
    const int segid = rgba[0] + 256 * rgba[1] + 65536 * rgba[2] - 1;
    if (segid >= 0 && segid < scene_.ngeom) {
      const mjvGeom& g = scene_.geoms[segid];
      ids[i] = g.objtype == mjOBJ_GEOM ? g.objid : -1;
    }
  }
  return ids;
}

std::vector<int> Renderer::render_geom_ids(int camera, LensImage lens_image) {
  const RenderPlan& p = ready(camera, lens_image, true);
  std::vector<int> ids = ideal_geom_ids(camera, p);
  if (p.fine_labels) return nearest(ids, p);
  if (p.remap) {  // through floats, exact for ids below 2^24 (cv::remap has no 32-bit integers)
    std::vector<float> f(ids.begin(), ids.end());
    const std::vector<float> out = remapped(f, p, *p.remap, CV_32FC1, cv::INTER_NEAREST, -1.0);
    ids.assign(out.begin(), out.end());
  }
  return ids;
}

std::vector<int> Renderer::render_geom_alone(int camera, int geom, LensImage lens_image) {
  if (geom < 0 || geom >= world_.model()->ngeom) {
    throw std::out_of_range("no geom " + std::to_string(geom));
  }
  struct Reset {
    int& geom;
    ~Reset() { geom = -1; }
  } reset{geom_alone_};
  geom_alone_ = geom;
  return render_geom_ids(camera, lens_image);
}

std::vector<double> Renderer::render_depth_mm(int camera, LensImage lens_image) {
  const RenderPlan& p = ready(camera, lens_image, true);
  const int width = p.width_px;
  const int height = p.height_px;
  // The fine plan's depth is the segmentation draw's own depth buffer: one draw (of 25 times the
  // pixels) gives each ideal pixel's geom and depth from the same rasterization.
  std::vector<int> ids;
  if (p.fine_labels)
    ids = ideal_geom_ids(camera, p);
  else
    draw(camera, p, false);
  std::vector<float> buffer(static_cast<std::size_t>(width) * height);
  mjr_readPixels(nullptr, buffer.data(), drawn_, &context_);
  // MuJoCo 2.2.2 draws with OpenGL's standard perspective projection (no reversed Z) between the
  // clipping planes znear and zfar, given as fractions of the model's extent (mjmodel.h), and
  // mjr_readPixels returns the window depth d in [0, 1]. Inverting d = (1/n - 1/z) / (1/n - 1/f)
  // gives the eye-space depth z = n f / (f - d (f - n)).
  const mjModel* m = world_.model();
  const double n = m->vis.map.znear * m->stat.extent, f = m->vis.map.zfar * m->stat.extent;
  const auto depth_of = [&](double d) {
    return d < 1.0 ? m_to_mm(n * f / (f - d * (f - n))) : 0.0;
  };
  if (p.fine_labels) return plane_depth(buffer, ids, p, depth_of);
  std::vector<double> depth(buffer.size(), 0.0);
  for (int y = 0; y < height; ++y) {
    const float* row =
        buffer.data() + static_cast<std::size_t>(height - 1 - y) * width;  // GL: bottom first
    for (int x = 0; x < width; ++x)
      depth[static_cast<std::size_t>(y) * width + x] = depth_of(row[x]);
  }
  // The camera-frame z of a surface is the same whichever pixel sees it: nearest, unblended.
  if (p.remap) depth = remapped(depth, p, *p.remap, CV_64FC1, cv::INTER_NEAREST, 0.0);
  return depth;
}

}  // namespace sm7::sim
