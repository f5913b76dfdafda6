#pragma once
// The one small interface behind which the OpenGL context lives, one implementation per back end
// (sim/gl_backend.hpp chooses): OSMesa (gl_context_osmesa.cpp: software, headless, drawing into a
// colour buffer in host memory) and EGL (gl_context_egl.cpp: a pbuffer surface, drawn and read
// back). OSMesa is gone from Mesa >= 25.1; EGL is not.
#include <cstdint>
#include <memory>
#include <string>

namespace sm7::sim {

class GlContext {
 public:
  virtual ~GlContext() = default;
  // Makes the context current on the calling thread, drawing into a width x height colour buffer
  // (a back end without a buffer in host memory ignores the size).
  virtual void make_current(int width, int height) = 0;
  // Whether there is a default framebuffer to draw into (else the renderer draws into MuJoCo's
  // off-screen framebuffer object), and whether it is in host memory (rgba() below; else the renderer
  // reads it back, mjr_readPixels).
  virtual bool default_framebuffer() const = 0;
  virtual bool host_framebuffer() const = 0;
  // The default framebuffer after rendering and glFinish: RGBA8, row 0 at the TOP, width * 4 bytes
  // per row, or nullptr where the backend's buffer is not in host memory.
  virtual const std::uint8_t* rgba() const = 0;
  virtual const char* backend() const = 0;
  // glGetString(GL_RENDERER) of this context, made current ("" when the driver gives none).
  virtual std::string renderer() const = 0;
};

// A context of the current back end (sim/gl_backend.hpp), loading its library on first use. One
// per Renderer; not shared between threads. Throws GlBackendError when the back end is unusable.
std::unique_ptr<GlContext> make_gl_context();

// The back ends' own factories (their library already loaded by load_gl_backend()).
std::unique_ptr<GlContext> make_osmesa_context();
std::unique_ptr<GlContext> make_egl_context();

// The back ends' libraries (their SONAMEs, as Debian's libosmesa6 and libegl1 install them) and the
// shared loading rule: dlopen with global symbols (MuJoCo's GL loader looks for them there), or a
// GlBackendError naming MUJOCO_GL, the library and dlerror().
inline constexpr const char* kOsmesaLibrary = "libOSMesa.so.8";
inline constexpr const char* kEglLibrary = "libEGL.so.1";
void* open_gl_library(const char* soname);
// A symbol of a library open_gl_library opened, or a GlBackendError naming it.
void* gl_library_symbol(void* library, const char* soname, const char* symbol);

}  // namespace sm7::sim
