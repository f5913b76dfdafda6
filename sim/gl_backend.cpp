#include "sim/gl_backend.hpp"

#include <dlfcn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <functional>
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
    throw GlBackendError(std::string("--gl ") + gl_backend_name(backend) +
                         ": this process already " + "renders with " + gl_backend_name(*g_loaded) +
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

namespace {

// What a forked child said, and how it ended.
struct ChildOutcome {
  bool ok = false;     // exited 0
  int signal = 0;      // the signal that killed it, or 0
  std::string output;  // what it wrote
};

// Runs `work` in a forked child, which writes its text to the parent and exits 0 (or 2 when `work`
// throws, writing the message): GL is loaded there, never in this process. nullopt: no child.
std::optional<ChildOutcome> in_child(const std::function<std::string()>& work) {
  int pipe_fds[2];
  if (::pipe(pipe_fds) != 0) return std::nullopt;
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(pipe_fds[0]);
    ::close(pipe_fds[1]);
    return std::nullopt;
  }
  if (pid == 0) {
    ::close(pipe_fds[0]);
    int code = 0;
    std::string text;
    try {
      text = work();
    } catch (const std::exception& e) {
      text = e.what(), code = 2;
    }
    [[maybe_unused]] const ssize_t n = ::write(pipe_fds[1], text.data(), text.size());
    ::_exit(code);  // no exit handlers: the GL library's are the parent's
  }
  ::close(pipe_fds[1]);
  ChildOutcome outcome;
  char buffer[512];
  for (ssize_t n; (n = ::read(pipe_fds[0], buffer, sizeof buffer)) != 0;) {
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) break;
    outcome.output.append(buffer, static_cast<std::size_t>(n));
  }
  ::close(pipe_fds[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  outcome.ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
  outcome.signal = WIFSIGNALED(status) ? WTERMSIG(status) : 0;
  return outcome;
}

}  // namespace

void check_gl_backend_in_child() {
  current_gl_backend();  // an unknown MUJOCO_GL is refused here, without a child
  const auto child = in_child([] {
    load_gl_backend();
    return std::string();
  });
  if (!child) throw GlBackendError(std::string("fork: ") + std::strerror(errno));
  const std::string name =
      std::string(kGlBackendVariable) + "=" + gl_backend_name(current_gl_backend());
  if (child->signal != 0) {
    throw GlBackendError(name + ": checking the back end killed its process (signal " +
                         std::to_string(child->signal) + ", " + strsignal(child->signal) + ")");
  }
  if (!child->ok) {
    throw GlBackendError(child->output.empty() ? name + ": the back end could not be loaded"
                                               : child->output);
  }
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

namespace {
std::optional<std::string>& this_process_renderer() {
  static std::optional<std::string> renderer;
  return renderer;
}
}  // namespace

std::optional<std::string> gl_renderer_of_this_process() {
  return this_process_renderer();
}

void record_gl_renderer(const std::string& renderer) {
  if (!this_process_renderer()) this_process_renderer() = renderer;
}

std::optional<std::string> gl_renderer_in_child() {
  const auto child = in_child([] {
    load_gl_backend();
    const std::unique_ptr<GlContext> context = make_gl_context();
    context->make_current(16, 16);
    return context->renderer();
  });
  if (!child || !child->ok) return std::nullopt;
  return child->output;
}

}  // namespace sm7::sim
