#pragma once
// Output files are written whole or not at all: each file is written into a hidden staging folder
// inside the output folder and renamed into place by commit(). A run that fails before commit()
// leaves nothing behind (the destructor removes the staging folder) and never touches existing files;
// a staging folder left by a killed process (its PID no longer runs) is removed by the next run.
// Messages name the file the user asked for, never the staging copy.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace sm7::app {

class StagedOutput {
 public:
  explicit StagedOutput(const std::filesystem::path& dir);  // creates dir (and parents) if missing
  ~StagedOutput();
  StagedOutput(const StagedOutput&) = delete;
  StagedOutput& operator=(const StagedOutput&) = delete;

  const std::filesystem::path& dir() const { return dir_; }
  // Where to write `name` now (inside the staging folder); name may contain sub-folders.
  std::filesystem::path stage(const std::string& name);
  void write_text(const std::string& name, const std::string& text);
  void write_bytes(const std::string& name, const std::vector<std::uint8_t>& bytes);
  // Renames every staged file into dir (replacing files of the same name) and removes the staging.
  void commit();

 private:
  std::filesystem::path dir_;
  std::filesystem::path staging_;
  std::vector<std::string> names_;
  bool committed_ = false;
  bool created_ = false;  // dir did not exist before
};

// Refuses, before any work, an output folder that can never be written: `/` or the home folder
// itself, an existing file, a path under a file, or a folder (or nearest existing parent) the user
// may not write. UserError naming the option's value and why.
void check_output_dir(const std::filesystem::path& dir);

// Writes one file atomically: a temporary file beside it, then rename.
void write_file_atomically(const std::filesystem::path& path, const std::string& text);

}  // namespace sm7::app
