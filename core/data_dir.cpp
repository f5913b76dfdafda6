#include "core/data_dir.hpp"

#include <dlfcn.h>
#include <link.h>

#include <cstdlib>
#include <fstream>
#include <stdexcept>
#include <system_error>

namespace sm7 {
namespace fs = std::filesystem;

fs::path binary_dir() {
  // An object of this code: the loader knows which program or shared object holds its address.
  static const char anchor = 0;
  Dl_info info{};
  void* extra = nullptr;
  if (::dladdr1(&anchor, &info, &extra, RTLD_DL_LINKMAP) != 0 && extra != nullptr) {
    const auto* map = static_cast<const link_map*>(extra);
    // The program itself has an empty name here; a shared object (the Python module) its path.
    if (map->l_name != nullptr && map->l_name[0] != '\0') {
      std::error_code ec;
      const fs::path object = fs::canonical(map->l_name, ec);
      if (!ec) return object.parent_path();
    }
  }
  std::error_code ec;
  const fs::path program = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::path() : program.parent_path();
}

std::string find_data_dir(const char* env_value, const fs::path& binary_folder) {
  if (env_value != nullptr && *env_value != '\0') return env_value;
  std::string looked;
  if (!binary_folder.empty()) {
    // <prefix>/bin and <prefix>/lib/python3/dist-packages/sm7 (the Python package's extension).
    for (const char* up : {"..", "../../../.."}) {
      const fs::path share = (binary_folder / up / "share" / "sm7sim").lexically_normal();
      std::error_code ec;
      if (fs::is_directory(share, ec)) return share.string();
      looked += share.string() + ", ";
    }
    for (fs::path folder = binary_folder;; folder = folder.parent_path()) {
      std::ifstream marker(folder / kBuildTreeMarker);
      std::string source_dir;
      if (marker && std::getline(marker, source_dir) && !source_dir.empty()) return source_dir;
      if (folder == folder.parent_path()) break;
    }
    looked += std::string(kBuildTreeMarker) + " in " + binary_folder.string() + " or above";
  } else {
    looked = "nothing (the program's own location is unknown)";
  }
  throw std::runtime_error(
      "no data folder (the one holding models/ and scenes/): set SM7_DATA_DIR to it; looked for " +
      looked);
}

std::string data_dir() {
  static const fs::path here = binary_dir();
  return find_data_dir(std::getenv("SM7_DATA_DIR"), here);
}

std::string models_dir() {
  if (const char* env = std::getenv("SM7_MODELS_DIR"); env != nullptr && *env != '\0') return env;
  return data_dir() + "/models";
}

}  // namespace sm7
