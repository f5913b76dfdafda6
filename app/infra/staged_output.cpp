#include "app/infra/staged_output.hpp"

#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <system_error>

#include "app/infra/errors.hpp"

namespace sm7::app {
namespace fs = std::filesystem;

namespace {

constexpr const char* kStagingPrefix = ".sm7-staging-";

// Writes data to path; a failure is reported under `shown`, the name the user knows.
void write_whole(const fs::path& path, const char* data, std::size_t size, const fs::path& shown) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(data, static_cast<std::streamsize>(size));
  out.close();
  if (!out) throw UserError(shown.string() + ": cannot be written (disk full or no permission?)");
}

// Staging folders of processes that no longer run (killed before they could clean up).
void remove_stale_staging(const fs::path& dir) {
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind(kStagingPrefix, 0) != 0) continue;
    const std::string pid_text = name.substr(std::strlen(kStagingPrefix));
    if (pid_text.empty() || pid_text.size() > 9 ||
        pid_text.find_first_not_of("0123456789") != std::string::npos)
      continue;
    const long pid = std::stol(pid_text);
    if (pid != ::getpid() && ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH)
      fs::remove_all(entry.path(), ec);
  }
}

}  // namespace

void check_output_dir(const fs::path& dir) {
  std::error_code ec;
  const fs::path absolute = fs::absolute(dir, ec);
  const fs::path canonical = fs::weakly_canonical(absolute, ec);
  const char* home = std::getenv("HOME");
  std::error_code home_ec;
  const bool is_root = canonical == canonical.root_path();
  const bool is_home =
      home && *home && fs::exists(home, home_ec) && fs::equivalent(canonical, home, home_ec);
  if (is_root || is_home) {
    throw UserError(dir.string() + ": -o: expected a folder for this command's output, not " +
                    (is_root ? "the root folder" : "the home folder") +
                    " itself (name a folder inside it)");
  }
  // The path itself, or the nearest part of it that exists.
  fs::path existing = absolute;
  while (!fs::exists(fs::symlink_status(existing, ec)) && existing != existing.parent_path())
    existing = existing.parent_path();
  const fs::file_status st = fs::status(existing, ec);
  if (ec) throw UserError(dir.string() + ": -o: cannot be used (" + ec.message() + ")");
  if (!fs::is_directory(st)) {
    throw UserError(
        dir.string() + ": -o: expected a folder, but " +
        (existing == absolute ? std::string("it is a file") : existing.string() + " is a file"));
  }
  if (::access(existing.c_str(), W_OK | X_OK) != 0) {
    throw UserError(dir.string() + ": -o: " + existing.string() +
                    " cannot be written (no permission)");
  }
}

StagedOutput::StagedOutput(const fs::path& dir) : dir_(dir) {
  std::error_code ec;
  created_ = !fs::exists(dir_, ec);
  fs::create_directories(dir_, ec);
  if (ec || !fs::is_directory(dir_)) {
    throw UserError(dir_.string() + ": cannot create the output folder (" + ec.message() + ")");
  }
  remove_stale_staging(dir_);
  staging_ = dir_ / (kStagingPrefix + std::to_string(::getpid()));
  fs::remove_all(staging_, ec);
  fs::create_directories(staging_, ec);
  if (ec) throw UserError(dir_.string() + ": cannot be written (" + ec.message() + ")");
}

StagedOutput::~StagedOutput() {
  std::error_code ec;
  fs::remove_all(staging_, ec);
  // A folder this output created and never filled (a failed write, a full disk) goes too.
  if (!committed_ && created_ && fs::is_empty(dir_, ec)) fs::remove(dir_, ec);
}

fs::path StagedOutput::stage(const std::string& name) {
  const fs::path path = staging_ / name;
  std::error_code ec;
  fs::create_directories(path.parent_path(), ec);
  names_.push_back(name);
  return path;
}

void StagedOutput::write_text(const std::string& name, const std::string& text) {
  write_whole(stage(name), text.data(), text.size(), dir_ / name);
}

void StagedOutput::write_bytes(const std::string& name, const std::vector<std::uint8_t>& bytes) {
  write_whole(stage(name), reinterpret_cast<const char*>(bytes.data()), bytes.size(), dir_ / name);
}

void StagedOutput::commit() {
  for (const auto& name : names_) {
    const fs::path target = dir_ / name;
    std::error_code ec;
    fs::create_directories(target.parent_path(), ec);
    fs::rename(staging_ / name, target, ec);
    if (ec) throw UserError(target.string() + ": cannot be written (" + ec.message() + ")");
  }
  committed_ = true;
}

void write_file_atomically(const fs::path& path, const std::string& text) {
  const fs::path tmp = path.string() + ".tmp-" + std::to_string(::getpid());
  write_whole(tmp, text.data(), text.size(), path);
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw UserError(path.string() + ": cannot be written");
  }
}

}  // namespace sm7::app
