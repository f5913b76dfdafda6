#include "app/plugin/plugin_loader.hpp"

#include <dlfcn.h>

#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <stdexcept>

#include "app/infra/errors.hpp"
#include "app/infra/provenance.hpp"
#include "controller/method_plugin.hpp"
#include "controller/method_registry.hpp"

namespace sm7::app {
namespace {

namespace fs = std::filesystem;

std::vector<LoadedPlugin>& plugins() {
  static std::vector<LoadedPlugin> loaded;
  return loaded;
}

std::string dl_error() {
  const char* e = ::dlerror();
  return e ? e : "unknown reason";
}

}  // namespace

std::string fnv1a64_hash(const std::string& bytes) {
  std::uint64_t h = 14695981039346656037ull;  // FNV-1a's offset basis and prime (64 bits)
  for (const unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  return std::string("fnv1a64:") + hex;
}

const std::vector<LoadedPlugin>& loaded_plugins() {
  return plugins();
}

const LoadedPlugin& load_plugin(const std::string& path, const std::string& what) {
  const std::string named = what + " '" + path + "'";
  std::error_code ec;
  if (path.empty() || !fs::is_regular_file(path, ec)) {
    throw UserError(
        named +
        ": no such file, or not a file (expected a method plug-in, a shared library built "
        "against sm7::method_sdk; docs/methods.md)");
  }
  const std::string canonical = fs::canonical(path, ec).string();
  if (ec) throw UserError(named + ": " + ec.message());
  for (const LoadedPlugin& p : plugins())
    if (p.path == canonical) return p;  // loaded before: its methods are known

  std::ifstream in(canonical, std::ios::binary);
  const std::string bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  if (!in.good() && !in.eof()) throw UserError(named + ": could not be read");

  ::dlerror();
  void* handle = ::dlopen(canonical.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) throw UserError(named + ": not a loadable library: " + dl_error());
  // A library that is refused stays mapped (its code may already run static initialisers); it adds
  // nothing, and loading it again is refused again.
  const auto symbol = [&](const char* name) {
    ::dlerror();
    void* s = ::dlsym(handle, name);
    if (!s) {
      throw UserError(named + ": not a method plug-in: it exports no '" + std::string(name) +
                      "' (SM7_METHOD_PLUGIN in controller/method_plugin.hpp defines it)");
    }
    return s;
  };
  const auto version = reinterpret_cast<controller::PluginApiVersionFunction>(
      symbol(controller::kPluginApiVersionSymbol));
  const auto fill =
      reinterpret_cast<controller::PluginMethodsFunction>(symbol(controller::kPluginMethodsSymbol));
  const int built_for = version();
  if (built_for != SM7_METHOD_API_VERSION) {
    throw UserError(named + ": built for method interface version " + std::to_string(built_for) +
                    ", this sm7sim has version " + std::to_string(SM7_METHOD_API_VERSION) +
                    " (rebuild it against this sm7sim's package)");
  }
  std::vector<controller::MethodSpec> specs;
  try {
    fill(&specs);
  } catch (const std::exception& e) {
    throw UserError(named + ": its methods could not be listed: " + e.what());
  }
  if (specs.empty()) throw UserError(named + ": a method plug-in that names no method");
  LoadedPlugin loaded{canonical, bytes.size(), fnv1a64_hash(bytes), {}};
  for (auto& spec : specs) {
    spec.source = canonical;
    loaded.methods.push_back(spec.name);
  }
  try {
    controller::add_methods(std::move(specs));
  } catch (const std::invalid_argument& e) {
    throw UserError(named + ": " + e.what());
  }
  add_provenance_plugin(loaded.path, loaded.size_bytes, loaded.content_hash);
  plugins().push_back(std::move(loaded));
  return plugins().back();
}

void load_plugins(const std::vector<std::string>& paths, const std::string& what) {
  for (const std::string& path : paths) load_plugin(path, what);
}

}  // namespace sm7::app
