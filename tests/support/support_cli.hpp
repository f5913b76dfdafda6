#pragma once
// Running the real sm7sim binary from tests, and scratch folders that clean up after themselves.
#include <filesystem>
#include <string>

namespace sm7::app::testing {

struct CliResult {
  int exit_code = -1;
  std::string out;  // stdout
  std::string err;  // stderr
};

// The paper's default scene in the source tree.
inline const std::string kPaperScene =
    std::string(SM7_SOURCE_DIR) + "/scenes/paper/no_obstacle.yaml";

// Runs `sm7sim ARGS` (the build's binary) with a shell, capturing both streams.
// env: variable assignments put before the program ("HOME=/tmp/x"), or "".
CliResult run_cli(const std::string& args, const std::string& env = "");

// A fresh folder under the system's temp dir, removed with everything in it on destruction.
class ScratchDir {
 public:
  explicit ScratchDir(const std::string& tag);
  ~ScratchDir();
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }
  // Writes a text file inside the folder and returns its path.
  std::filesystem::path write(const std::string& name, const std::string& text) const;

 private:
  std::filesystem::path path_;
};

std::string read_text(const std::filesystem::path& path);

}  // namespace sm7::app::testing
