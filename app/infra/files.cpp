#include "app/infra/files.hpp"

#include <unistd.h>

#include <system_error>

namespace sm7::app {
namespace fs = std::filesystem;

std::string file_problem(const fs::path& path) {
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec && ec != std::errc::no_such_file_or_directory) return "cannot be read: " + ec.message();
  if (!fs::exists(st)) return "no such file";
  if (fs::is_directory(st)) return "a directory";
  if (!fs::is_regular_file(st)) return "not a regular file";
  if (::access(path.c_str(), R_OK) != 0) return "cannot be read: no permission";
  return "";
}

}  // namespace sm7::app
