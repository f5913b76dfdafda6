// The OSMesa back end: libOSMesa is opened at run time (sim/gl_backend.hpp), never linked, so a
// process rendering with EGL holds no trace of it.
#include <GL/osmesa.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "sim/gl_backend.hpp"
#include "sim/gl_context.hpp"

namespace sm7::sim {
namespace {

// The few OSMesa calls the context makes, taken from the library once it is loaded.
struct OsmesaApi {
  decltype(&OSMesaCreateContextAttribs) create_context_attribs = nullptr;
  decltype(&OSMesaDestroyContext) destroy_context = nullptr;
  decltype(&OSMesaMakeCurrent) make_current = nullptr;
  decltype(&OSMesaPixelStore) pixel_store = nullptr;
  const GLubyte* (*get_string)(GLenum) = nullptr;  // glGetString
};
OsmesaApi g_api;

class OsmesaContext final : public GlContext {
 public:
  OsmesaContext() {
    const int attributes[] = {OSMESA_FORMAT,
                              OSMESA_RGBA,
                              OSMESA_DEPTH_BITS,
                              24,
                              OSMESA_STENCIL_BITS,
                              8,
                              OSMESA_PROFILE,
                              OSMESA_COMPAT_PROFILE,
                              0};
    context_ = g_api.create_context_attribs(attributes, nullptr);
    if (context_ == nullptr) throw std::runtime_error("OSMesaCreateContextAttribs failed");
  }
  ~OsmesaContext() override { g_api.destroy_context(context_); }
  OsmesaContext(const OsmesaContext&) = delete;
  OsmesaContext& operator=(const OsmesaContext&) = delete;

  void make_current(int width, int height) override {
    if (width <= 0 || height <= 0)
      throw std::invalid_argument("OSMesa buffer size must be positive");
    if (width != width_ || height != height_) {
      buffer_.assign(static_cast<std::size_t>(width) * height * 4, 0);
      width_ = width;
      height_ = height;
    }
    if (!g_api.make_current(context_, buffer_.data(), GL_UNSIGNED_BYTE, width, height)) {
      throw std::runtime_error("OSMesaMakeCurrent failed");
    }
    g_api.pixel_store(OSMESA_Y_UP, 0);  // row 0 of buffer_ is the top of the image
  }
  bool default_framebuffer() const override { return true; }
  bool host_framebuffer() const override { return true; }
  const std::uint8_t* rgba() const override { return buffer_.data(); }
  const char* backend() const override { return "osmesa"; }
  std::string renderer() const override {
    const GLubyte* name = g_api.get_string(GL_RENDERER);
    return name != nullptr ? reinterpret_cast<const char*>(name) : "";
  }

 private:
  OSMesaContext context_ = nullptr;
  std::vector<std::uint8_t> buffer_;
  int width_ = 0;
  int height_ = 0;
};

template <typename F>
void take(F& f, void* library, const char* symbol) {
  f = reinterpret_cast<F>(gl_library_symbol(library, kOsmesaLibrary, symbol));
}

}  // namespace

void load_osmesa_library() {
  void* library = open_gl_library(kOsmesaLibrary);  // kept open for the process's life
  take(g_api.create_context_attribs, library, "OSMesaCreateContextAttribs");
  take(g_api.destroy_context, library, "OSMesaDestroyContext");
  take(g_api.make_current, library, "OSMesaMakeCurrent");
  take(g_api.pixel_store, library, "OSMesaPixelStore");
  take(g_api.get_string, library, "glGetString");
}

std::unique_ptr<GlContext> make_osmesa_context() {
  return std::make_unique<OsmesaContext>();
}

}  // namespace sm7::sim
