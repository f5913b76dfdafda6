#pragma once
// Which OpenGL back end renders, chosen at run time: OSMesa (the default: software, no display, no
// GPU) or EGL (a GPU's driver through EGL's device platform, else Mesa's surfaceless platform, so a
// node with a GPU renders on it). The choice is MuJoCo's own variable MUJOCO_GL (`osmesa`, `egl`),
// or the program's `--gl`, which overrides it.
//
// Only the chosen back end's library is ever loaded (dlopen, with its symbols global): libmujoco
// 2.2.2 links no GL library and, at mjr_makeContext, takes the first of eglGetProcAddress and
// OSMesaGetProcAddress it finds in the process, so the two libraries must never meet in one
// process. Once a back end is loaded a process keeps it; asking for the other one is an error.
#include <optional>
#include <stdexcept>
#include <string>

namespace sm7::sim {

enum class GlBackend { kOsmesa, kEgl };

// The environment variable that names the back end, as MuJoCo's users know it.
inline constexpr const char* kGlBackendVariable = "MUJOCO_GL";

// The back end's name in MUJOCO_GL and --gl, and back (nullopt for any other text).
const char* gl_backend_name(GlBackend backend);
std::optional<GlBackend> parse_gl_backend(const std::string& name);

// A back end that cannot be chosen or loaded: an unknown name, a library that is missing, a display
// or context that cannot be made. The message names MUJOCO_GL (or --gl) and what failed; the
// programs report it as bad input (exit 2).
struct GlBackendError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Chooses the back end for this process (the programs' --gl); before any rendering. Throws
// GlBackendError when the other back end is already loaded.
void select_gl_backend(GlBackend backend);

// The back end this process renders with: the one selected, else MUJOCO_GL's (unset or empty:
// OSMesa). Throws GlBackendError for an unknown MUJOCO_GL.
GlBackend current_gl_backend();

// Loads the current back end's library and checks that it can make a context (EGL: a display is
// initialized), so a program can refuse an unusable back end before it starts any work. Idempotent.
// Throws GlBackendError naming what failed.
void load_gl_backend();

// The same check made in a child process (fork, load_gl_backend, exit), so that this process loads
// no GL library: a process that forks rendering workers must not hold EGL's driver state or Mesa's
// threads, which a fork does not carry over (the workers hung at their first EGL call). Throws
// GlBackendError with the child's message when the back end cannot be used. Call it while the
// process has one thread.
void check_gl_backend_in_child();

// What renders (provenance.json): glGetString(GL_RENDERER) of the first renderer this process made
// (Renderer records it), or nullopt when it made none.
std::optional<std::string> gl_renderer_of_this_process();
void record_gl_renderer(const std::string& renderer);
// The same string of a context of the current back end made in a child process (fork), for a
// process whose rendering ran in its workers: this one loads no GL library. nullopt when the back
// end cannot make a context.
std::optional<std::string> gl_renderer_in_child();

}  // namespace sm7::sim
