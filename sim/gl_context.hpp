#pragma once
// The one small interface behind which the OpenGL context lives. Today: OSMesa (software, headless:
// no display, no X server, no GPU). OSMesa is gone from Mesa >= 25.1; an EGL backend would implement
// the same three calls.
#include <cstdint>
#include <memory>

namespace sm7::sim {

class GlContext {
 public:
  virtual ~GlContext() = default;
  // Makes the context current on the calling thread, drawing into a width x height colour buffer.
  virtual void make_current(int width, int height) = 0;
  // The default framebuffer after rendering and glFinish: RGBA8, row 0 at the TOP, width * 4 bytes
  // per row, or nullptr where the backend's buffer is not in host memory.
  virtual const std::uint8_t* rgba() const = 0;
  virtual const char* backend() const = 0;
};

// An OSMesa context with a 24-bit depth buffer. One per Renderer; not shared between threads.
std::unique_ptr<GlContext> make_osmesa_context();

}  // namespace sm7::sim
