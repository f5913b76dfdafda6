#include "app/infra/staged_output.hpp"

#include <unistd.h>

#include <fstream>
#include <system_error>

#include "app/infra/errors.hpp"

namespace sm7::app {
namespace fs = std::filesystem;

namespace {
void write_whole(const fs::path& path, const char* data, std::size_t size) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(data, static_cast<std::streamsize>(size));
  out.close();
  if (!out) throw UserError(path.string() + ": cannot be written (disk full or no permission?)");
}
}  // namespace

StagedOutput::StagedOutput(const fs::path& dir) : dir_(dir) {
  std::error_code ec;
  fs::create_directories(dir_, ec);
  if (ec || !fs::is_directory(dir_)) {
    throw UserError(dir_.string() + ": cannot create the output folder (" + ec.message() + ")");
  }
  staging_ = dir_ / (".sm7-staging-" + std::to_string(::getpid()));
  fs::remove_all(staging_, ec);
  fs::create_directories(staging_, ec);
  if (ec) throw UserError(staging_.string() + ": cannot be created (" + ec.message() + ")");
}

StagedOutput::~StagedOutput() {
  std::error_code ec;
  fs::remove_all(staging_, ec);
}

fs::path StagedOutput::stage(const std::string& name) {
  const fs::path path = staging_ / name;
  std::error_code ec;
  fs::create_directories(path.parent_path(), ec);
  names_.push_back(name);
  return path;
}

void StagedOutput::write_text(const std::string& name, const std::string& text) {
  write_whole(stage(name), text.data(), text.size());
}

void StagedOutput::write_bytes(const std::string& name, const std::vector<std::uint8_t>& bytes) {
  write_whole(stage(name), reinterpret_cast<const char*>(bytes.data()), bytes.size());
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
  write_whole(tmp, text.data(), text.size());
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw UserError(path.string() + ": cannot be written");
  }
}

}  // namespace sm7::app
