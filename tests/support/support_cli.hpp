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
// The same for another copy of the program (or any program).
CliResult run_program(const std::filesystem::path& program, const std::string& args,
                      const std::string& env = "");

// Sets (or, with nullptr, removes) an environment variable for the programs a test runs, and puts
// back what was there when it goes out of scope.
class ScopedEnv {
 public:
  ScopedEnv(std::string name, const char* value);
  ~ScopedEnv();
  ScopedEnv(const ScopedEnv&) = delete;
  ScopedEnv& operator=(const ScopedEnv&) = delete;

 private:
  std::string name_, old_;
  bool had_ = false;
};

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

// A path in single quotes, for a command line run_cli gives the shell (paths here hold no quote).
std::string single_quoted(const std::filesystem::path& path);

// A Python that cannot import matplotlib (a minimal machine's), for SM7_PYTHON: a script in `dir`
// running Debian's python3 with -S, which leaves out its site-packages.
std::filesystem::path python_without_matplotlib(const ScratchDir& dir);

// How many times `text` holds `part`.
int count_of(const std::string& text, const std::string& part);

}  // namespace sm7::app::testing
