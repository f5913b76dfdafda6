#pragma once
// The public interface of a method plug-in (docs/methods.md, "Writing a method"): a shared library,
// built against the installed package (find_package(sm7sim CONFIG), target sm7::method_sdk), that
// exports two C entry points with SM7_METHOD_PLUGIN(fill): the interface version it was compiled
// with, and its methods as controller::MethodSpec (name, summary, parameter schema, `missing`,
// `make`). `sm7sim --plugin PATH` (or a scenario's or sweep spec's `plugins:`) loads it
// (app/plugin/plugin_loader.hpp) before any method name is read; its methods are then named,
// checked and made like the built-in ones.
//
// What a method may know: only what controller/estimation_method.hpp hands it, that is the
// observations (every sample so far: the look, F (1) of the encoders, the pixel; the target's
// pixels) and what the scenario states the user knows of each camera (controller::CameraKnowledge),
// besides the user's own plan (the commanded trajectory) and the loop's fixed settings
// (EstimationContext). Nothing of the simulated world (the cameras' true poses or intrinsics, the
// target's true position) reaches it, and it must not look for it elsewhere. Looks and moves are
// paid for: every calibration move and refinement look it asks for is a move of the arm and a frame
// of every camera, counted in the trial's extra_moves and extra_frames.
//
// The version: SM7_METHOD_API_VERSION changes whenever a type a plug-in sees changes, that is any
// type of controller/estimation_method.hpp or controller/method_registry.hpp (and the headers they
// include) in a way that changes its layout or meaning; a library built for another version is
// refused, naming both numbers. The loader never unloads a library.
#include <vector>

#include "controller/estimation_method.hpp"
#include "controller/method_registry.hpp"

// The interface version this header describes.
#define SM7_METHOD_API_VERSION 2

namespace sm7::controller {

// The entry points' names (looked up with dlsym) and types.
inline constexpr const char* kPluginApiVersionSymbol = "sm7_method_api_version";
inline constexpr const char* kPluginMethodsSymbol = "sm7_method_plugin_methods";
using PluginApiVersionFunction = int (*)();
// Appends the library's methods to *out; may throw (a bad spec: the loader names the library).
using PluginMethodsFunction = void (*)(std::vector<MethodSpec>* out);

}  // namespace sm7::controller

// In one source file of the plug-in, at namespace scope: FILL is a function
// void FILL(std::vector<sm7::controller::MethodSpec>&) that appends the library's methods. Their
// `source` is set by the loader (the library's path).
#define SM7_METHOD_PLUGIN(FILL)                                                     \
  extern "C" __attribute__((visibility("default"))) int sm7_method_api_version() {  \
    return SM7_METHOD_API_VERSION;                                                  \
  }                                                                                 \
  extern "C" __attribute__((visibility("default"))) void sm7_method_plugin_methods( \
      std::vector<::sm7::controller::MethodSpec>* out) {                            \
    FILL(*out);                                                                     \
  }
