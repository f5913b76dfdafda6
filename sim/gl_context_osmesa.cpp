#include <GL/osmesa.h>

#include <stdexcept>
#include <vector>

#include "sim/gl_context.hpp"

namespace sm7::sim {
namespace {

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
    context_ = OSMesaCreateContextAttribs(attributes, nullptr);
    if (context_ == nullptr) throw std::runtime_error("OSMesaCreateContextAttribs failed");
  }
  ~OsmesaContext() override { OSMesaDestroyContext(context_); }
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
    if (!OSMesaMakeCurrent(context_, buffer_.data(), GL_UNSIGNED_BYTE, width, height)) {
      throw std::runtime_error("OSMesaMakeCurrent failed");
    }
    OSMesaPixelStore(OSMESA_Y_UP, 0);  // row 0 of buffer_ is the top of the image
  }
  const std::uint8_t* rgba() const override { return buffer_.data(); }
  const char* backend() const override { return "osmesa"; }

 private:
  OSMesaContext context_ = nullptr;
  std::vector<std::uint8_t> buffer_;
  int width_ = 0;
  int height_ = 0;
};

}  // namespace

std::unique_ptr<GlContext> make_osmesa_context() {
  return std::make_unique<OsmesaContext>();
}

}  // namespace sm7::sim
