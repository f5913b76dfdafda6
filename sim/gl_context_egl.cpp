// The EGL back end: libEGL is opened at run time (sim/gl_backend.hpp), never linked, so a process
// rendering with OSMesa holds no trace of it. One display per process: the first GPU that EGL's
// device platform (EGL_EXT_device_enumeration) lists and that initializes, else the first device
// that initializes (Mesa lists its software rasterizer, llvmpipe, as a device too), else Mesa's
// surfaceless platform; EGL_PLATFORM=surfaceless asks for the last directly. Contexts are
// compatibility-profile desktop OpenGL (MuJoCo 2.2.2 draws with the fixed-function pipeline), each
// drawing into a pbuffer of the image's size (RGBA8, 24-bit depth, 8-bit stencil: OSMesa's buffer),
// which the renderer reads back. With MuJoCo's off-screen framebuffer object instead (its depth
// buffer is not OSMesa's) llvmpipe's images differed from OSMesa's in about 10 % of the bytes
// (colour, segmentation and depth of tests/sim/render_test_gl_backends.cpp); with the pbuffer they
// are the same bytes.
#define EGL_EGL_PROTOTYPES 0  // every call goes through a pointer taken from the loaded library
#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "sim/gl_backend.hpp"
#include "sim/gl_context.hpp"

namespace sm7::sim {
namespace {

struct EglApi {
  PFNEGLGETPROCADDRESSPROC get_proc_address = nullptr;
  PFNEGLGETERRORPROC get_error = nullptr;
  PFNEGLQUERYSTRINGPROC query_string = nullptr;
  PFNEGLINITIALIZEPROC initialize = nullptr;
  PFNEGLBINDAPIPROC bind_api = nullptr;
  PFNEGLCHOOSECONFIGPROC choose_config = nullptr;
  PFNEGLCREATECONTEXTPROC create_context = nullptr;
  PFNEGLDESTROYCONTEXTPROC destroy_context = nullptr;
  PFNEGLMAKECURRENTPROC make_current = nullptr;
  PFNEGLCREATEPBUFFERSURFACEPROC create_pbuffer_surface = nullptr;
  PFNEGLDESTROYSURFACEPROC destroy_surface = nullptr;
  PFNEGLGETCURRENTCONTEXTPROC get_current_context = nullptr;
  PFNEGLGETPLATFORMDISPLAYEXTPROC get_platform_display = nullptr;
  PFNEGLQUERYDEVICESEXTPROC query_devices = nullptr;
  PFNEGLQUERYDEVICESTRINGEXTPROC query_device_string = nullptr;
};
EglApi g_api;
EGLDisplay g_display = EGL_NO_DISPLAY;
EGLConfig g_config = EGL_NO_CONFIG_KHR;
std::string g_display_name;  // which platform and device, for messages

std::string egl_error(const char* what) {
  char code[16];
  std::snprintf(code, sizeof(code), "0x%04x", static_cast<unsigned>(g_api.get_error()));
  return std::string(kGlBackendVariable) + "=egl: " + what + " failed (EGL error " + code + ")";
}

bool has_extension(const char* list, const char* name) {
  if (list == nullptr) return false;
  const std::size_t n = std::strlen(name);
  for (const char* p = std::strstr(list, name); p != nullptr; p = std::strstr(p + n, name))
    if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0')) return true;
  return false;
}

template <typename F>
void take(F& f, void* library, const char* symbol) {
  f = reinterpret_cast<F>(gl_library_symbol(library, kEglLibrary, symbol));
}
template <typename F>
void take_extension(F& f, const char* symbol) {
  f = reinterpret_cast<F>(g_api.get_proc_address(symbol));
}

bool initialize(EGLDisplay display) {
  EGLint major = 0, minor = 0;
  return display != EGL_NO_DISPLAY && g_api.initialize(display, &major, &minor) == EGL_TRUE;
}

// The device platform's display: a GPU first (a DRM device file or NVIDIA's CUDA device), else any.
bool open_device_display() {
  const char* client = g_api.query_string(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  if (!has_extension(client, "EGL_EXT_platform_device") || g_api.query_devices == nullptr ||
      g_api.get_platform_display == nullptr)
    return false;
  EGLint count = 0;
  if (!g_api.query_devices(0, nullptr, &count) || count <= 0) return false;
  std::vector<EGLDeviceEXT> devices(static_cast<std::size_t>(count));
  if (!g_api.query_devices(count, devices.data(), &count)) return false;
  for (const bool want_gpu : {true, false}) {
    for (EGLint i = 0; i < count; ++i) {
      const char* ext = g_api.query_device_string != nullptr
                            ? g_api.query_device_string(devices[i], EGL_EXTENSIONS)
                            : nullptr;
      const bool gpu =
          has_extension(ext, "EGL_EXT_device_drm") || has_extension(ext, "EGL_NV_device_cuda");
      if (gpu != want_gpu) continue;
      const EGLDisplay display =
          g_api.get_platform_display(EGL_PLATFORM_DEVICE_EXT, devices[i], nullptr);
      if (initialize(display)) {
        g_display = display;
        g_display_name = "device " + std::to_string(i) + (gpu ? " (a GPU)" : " (software)");
        return true;
      }
    }
  }
  return false;
}

bool open_surfaceless_display() {
  const char* client = g_api.query_string(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  if (!has_extension(client, "EGL_MESA_platform_surfaceless") ||
      g_api.get_platform_display == nullptr)
    return false;
  const EGLDisplay display =
      g_api.get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  if (!initialize(display)) return false;
  g_display = display;
  g_display_name = "Mesa's surfaceless platform";
  return true;
}

class EglContext final : public GlContext {
 public:
  EglContext() {
    const EGLint attributes[] = {EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                 EGL_CONTEXT_OPENGL_COMPATIBILITY_PROFILE_BIT, EGL_NONE};
    if (!g_api.bind_api(EGL_OPENGL_API)) throw GlBackendError(egl_error("eglBindAPI(OpenGL)"));
    context_ = g_api.create_context(g_display, g_config, EGL_NO_CONTEXT, attributes);
    if (context_ == EGL_NO_CONTEXT)
      throw GlBackendError(egl_error(("eglCreateContext on " + g_display_name).c_str()));
  }
  ~EglContext() override {
    if (g_api.get_current_context() == context_)
      g_api.make_current(g_display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    if (surface_ != EGL_NO_SURFACE) g_api.destroy_surface(g_display, surface_);
    g_api.destroy_context(g_display, context_);
  }
  EglContext(const EglContext&) = delete;
  EglContext& operator=(const EglContext&) = delete;

  // A pbuffer of the image's size is the default framebuffer: RGBA8, 24-bit depth, 8-bit stencil,
  // as OSMesa's, so both back ends draw into the same kind of buffer.
  void make_current(int width, int height) override {
    if (width <= 0 || height <= 0) throw std::invalid_argument("EGL buffer size must be positive");
    if (width != width_ || height != height_) {
      if (g_api.get_current_context() == context_)
        g_api.make_current(g_display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
      if (surface_ != EGL_NO_SURFACE) g_api.destroy_surface(g_display, surface_);
      const EGLint size[] = {EGL_WIDTH, width, EGL_HEIGHT, height, EGL_NONE};
      surface_ = g_api.create_pbuffer_surface(g_display, g_config, size);
      if (surface_ == EGL_NO_SURFACE)
        throw std::runtime_error(egl_error("eglCreatePbufferSurface"));
      width_ = width;
      height_ = height;
    }
    if (!g_api.make_current(g_display, surface_, surface_, context_))
      throw std::runtime_error(egl_error("eglMakeCurrent"));
  }
  bool default_framebuffer() const override { return true; }
  bool host_framebuffer() const override { return false; }
  const std::uint8_t* rgba() const override { return nullptr; }
  const char* backend() const override { return "egl"; }
  std::string renderer() const override {
    using GetString = const unsigned char* (*)(unsigned int);
    const auto get_string = reinterpret_cast<GetString>(g_api.get_proc_address("glGetString"));
    constexpr unsigned int kGlRenderer = 0x1F01;  // GL_RENDERER
    const unsigned char* name = get_string != nullptr ? get_string(kGlRenderer) : nullptr;
    return name != nullptr ? reinterpret_cast<const char*>(name) : "";
  }

 private:
  EGLContext context_ = EGL_NO_CONTEXT;
  EGLSurface surface_ = EGL_NO_SURFACE;
  int width_ = 0, height_ = 0;
};

}  // namespace

void load_egl_library() {
  void* library = open_gl_library(kEglLibrary);  // kept open for the process's life
  take(g_api.get_proc_address, library, "eglGetProcAddress");
  take(g_api.get_error, library, "eglGetError");
  take(g_api.query_string, library, "eglQueryString");
  take(g_api.initialize, library, "eglInitialize");
  take(g_api.bind_api, library, "eglBindAPI");
  take(g_api.choose_config, library, "eglChooseConfig");
  take(g_api.create_context, library, "eglCreateContext");
  take(g_api.destroy_context, library, "eglDestroyContext");
  take(g_api.make_current, library, "eglMakeCurrent");
  take(g_api.create_pbuffer_surface, library, "eglCreatePbufferSurface");
  take(g_api.destroy_surface, library, "eglDestroySurface");
  take(g_api.get_current_context, library, "eglGetCurrentContext");
  take_extension(g_api.get_platform_display, "eglGetPlatformDisplayEXT");
  take_extension(g_api.query_devices, "eglQueryDevicesEXT");
  take_extension(g_api.query_device_string, "eglQueryDeviceStringEXT");

  const char* platform = std::getenv("EGL_PLATFORM");
  const bool surfaceless_only = platform != nullptr && std::strcmp(platform, "surfaceless") == 0;
  if (!(surfaceless_only ? false : open_device_display()) && !open_surfaceless_display()) {
    throw GlBackendError(std::string(kGlBackendVariable) +
                         "=egl: no EGL display could be initialized (neither a device of "
                         "EGL_EXT_platform_device nor Mesa's surfaceless platform); is a GPU "
                         "driver's or Mesa's EGL (libegl-mesa0) installed?");
  }
  const EGLint config_attributes[] = {EGL_RENDERABLE_TYPE,
                                      EGL_OPENGL_BIT,
                                      EGL_SURFACE_TYPE,
                                      EGL_PBUFFER_BIT,
                                      EGL_RED_SIZE,
                                      8,
                                      EGL_GREEN_SIZE,
                                      8,
                                      EGL_BLUE_SIZE,
                                      8,
                                      EGL_ALPHA_SIZE,
                                      8,
                                      EGL_DEPTH_SIZE,
                                      24,
                                      EGL_STENCIL_SIZE,
                                      8,
                                      EGL_NONE};
  EGLint configs = 0;
  if (!g_api.choose_config(g_display, config_attributes, &g_config, 1, &configs) || configs < 1) {
    throw GlBackendError(std::string(kGlBackendVariable) + "=egl: " + g_display_name +
                         " has no OpenGL configuration with RGBA8, 24-bit depth and 8-bit stencil");
  }
  // A first context proves the display can make one, before any work starts.
  EglContext probe;
}

std::unique_ptr<GlContext> make_egl_context() {
  return std::make_unique<EglContext>();
}

}  // namespace sm7::sim
