#include "sim/gl_backend.hpp"

#include <dlfcn.h>

#include <cstdlib>
#include <mutex>

#include "sim/gl_context.hpp"

namespace sm7::sim {
namespace {

std::mutex g_mutex;
std::optional<GlBackend> g_selected;  // --gl
std::optional<GlBackend> g_loaded;    // the back end whose library this process loaded

GlBackend backend_locked() {
  if (g_loaded) return *g_loaded;
  if (g_selected) return *g_selected;
  const char* value = std::getenv(kGlBackendVariable);
  if (value == nullptr || *value == '\0') return GlBackend::kOsmesa;
  if (const auto backend = parse_gl_backend(value)) return *backend;
  throw GlBackendError(std::string(kGlBackendVariable) + "='" + value +
                       "' is no GL back end of sm7sim: expected 'osmesa' (the default) or 'egl'");
}

const char* library_of(GlBackend backend) {
  return backend == GlBackend::kEgl ? kEglLibrary : kOsmesaLibrary;
}

}  // namespace

// Defined by the back ends' files: open the library and check it can render (EGL: a display).
void load_osmesa_library();
void load_egl_library();

const char* gl_backend_name(GlBackend backend) {
  return backend == GlBackend::kEgl ? "egl" : "osmesa";
}

std::optional<GlBackend> parse_gl_backend(const std::string& name) {
  if (name == "osmesa") return GlBackend::kOsmesa;
  if (name == "egl") return GlBackend::kEgl;
  return std::nullopt;
}

void select_gl_backend(GlBackend backend) {
  std::lock_guard lock(g_mutex);
  if (g_loaded && *g_loaded != backend) {
    throw GlBackendError(std::string("--gl ") + gl_backend_name(backend) + ": this process already " +
                         "renders with " + gl_backend_name(*g_loaded) +
                         " (the two back ends never share a process)");
  }
  g_selected = backend;
}

GlBackend current_gl_backend() {
  std::lock_guard lock(g_mutex);
  return backend_locked();
}

void load_gl_backend() {
  std::lock_guard lock(g_mutex);
  const GlBackend backend = backend_locked();
  if (g_loaded) return;  // backend_locked() returned it
  const GlBackend other = backend == GlBackend::kEgl ? GlBackend::kOsmesa : GlBackend::kEgl;
  if (void* loaded = dlopen(library_of(other), RTLD_LAZY | RTLD_NOLOAD)) {
    dlclose(loaded);
    throw GlBackendError(std::string(kGlBackendVariable) + "=" + gl_backend_name(backend) +
                         ": this process has already loaded " + library_of(other) +
                         ", the other back end's library; MuJoCo would take its GL functions");
  }
  if (backend == GlBackend::kEgl)
    load_egl_library();
  else
    load_osmesa_library();
  g_loaded = backend;
}

void* open_gl_library(const char* soname) {
  void* library = dlopen(soname, RTLD_NOW | RTLD_GLOBAL);
  if (library == nullptr) {
    const char* why = dlerror();
    throw GlBackendError(std::string(kGlBackendVariable) + ": cannot load " + soname + " (" +
                         (why != nullptr ? why : "dlopen failed") + ")");
  }
  return library;
}

void* gl_library_symbol(void* library, const char* soname, const char* symbol) {
  void* address = dlsym(library, symbol);
  if (address == nullptr)
    throw GlBackendError(std::string(kGlBackendVariable) + ": " + soname + " has no " + symbol);
  return address;
}

std::unique_ptr<GlContext> make_gl_context() {
  load_gl_backend();
  return current_gl_backend() == GlBackend::kEgl ? make_egl_context() : make_osmesa_context();
}

}  // namespace sm7::sim
