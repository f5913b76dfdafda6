#pragma once
// Method plug-ins (controller/method_plugin.hpp): a shared library loaded at run time whose methods
// join the registry (controller::add_methods) with the library's path as their source. Loaded by
// `--plugin PATH` of run, paper, compare, sweep, bench and methods, and by a scenario's or sweep
// spec's `plugins:` key, always before any method name is read. A library is loaded once per
// process (its canonical path); loading it again is a no-op. Libraries are never unloaded: the
// methods they made may live until the process ends.
#include <cstdint>
#include <string>
#include <vector>

namespace sm7::app {

struct LoadedPlugin {
  std::string path;  // canonical
  std::uintmax_t size_bytes = 0;
  std::string content_hash;          // "fnv1a64:" and 16 hex digits of the file's bytes
  std::vector<std::string> methods;  // the names it added, in its order
};

// Loads the library at `path` (relative to the working directory) and adds its methods; also
// records it in provenance.json (app/infra/provenance.hpp). Throws UserError naming `what` (the
// option or the file and key that named it, e.g. "--plugin" or "scene.yaml:3: plugins[0]"), the
// path and the reason: not found, not a loadable library (dlerror's words), a missing entry point
// (its name), another interface version (both numbers), a method's name already taken or given
// twice, or a bad spec (add_methods' message).
const LoadedPlugin& load_plugin(const std::string& path, const std::string& what = "--plugin");
void load_plugins(const std::vector<std::string>& paths, const std::string& what = "--plugin");

// Every library loaded so far, in the order loaded.
const std::vector<LoadedPlugin>& loaded_plugins();

// 64-bit FNV-1a of `bytes` as "fnv1a64:" and 16 lower-case hex digits.
std::string fnv1a64_hash(const std::string& bytes);

}  // namespace sm7::app
