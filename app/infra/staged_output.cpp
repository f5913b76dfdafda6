#include "app/infra/staged_output.hpp"

#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <system_error>

#include "app/infra/errors.hpp"

namespace sm7::app {
namespace fs = std::filesystem;

namespace {

constexpr const char* kStagingTag = ".sm7-staging-";  // .NAME.sm7-staging-PID beside NAME
constexpr const char* kOldTag = ".sm7-old-";          // .NAME.sm7-old-PID beside NAME

void at(CommitPoint point) {
  if (commit_test_hooks().at) commit_test_hooks().at(point);
}

// Writes data to path; a failure is reported under `shown`, the name the user knows.
void write_whole(const fs::path& path, const char* data, std::size_t size, const fs::path& shown) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(data, static_cast<std::streamsize>(size));
  out.close();
  if (!out) throw UserError(shown.string() + ": cannot be written (disk full or no permission?)");
}

// The folder a command replaces: absolute, symlinks resolved, no trailing separator.
fs::path resolved(const fs::path& dir) {
  std::error_code ec;
  fs::path p = fs::weakly_canonical(fs::absolute(dir, ec), ec).lexically_normal();
  if (p.filename().empty() && p != p.root_path()) p = p.parent_path();
  return p;
}

// True when `inner` is `outer` or lies below it (both as resolved() gives them).
bool is_within(const fs::path& inner, const fs::path& outer) {
  const auto [o, i] = std::mismatch(outer.begin(), outer.end(), inner.begin(), inner.end());
  return o == outer.end();
}

// ".NAME" + tag: the prefix of what a commit into target puts beside it.
std::string prefix_beside(const fs::path& target, const char* tag) {
  std::string prefix(1, '.');
  prefix.append(target.filename().string()).append(tag);
  return prefix;
}

fs::path beside(const fs::path& target, const char* tag, long pid) {
  return target.parent_path() / prefix_beside(target, tag).append(std::to_string(pid));
}

// The PID of a name `prefix` + digits, if it is one and that process no longer runs.
std::optional<long> dead_pid(const std::string& name, const std::string& prefix) {
  if (name.rfind(prefix, 0) != 0) return std::nullopt;
  const std::string digits = name.substr(prefix.size());
  if (digits.empty() || digits.size() > 9 ||
      digits.find_first_not_of("0123456789") != std::string::npos)
    return std::nullopt;
  const long pid = std::stol(digits);
  if (pid == ::getpid() || ::kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH)
    return std::nullopt;
  return pid;
}

// What a killed process left of a commit into target: its old folder moved aside comes back if
// target is missing (the kill fell between the two renames) and goes otherwise; its staging
// folders go (inside target too, where earlier versions staged).
void recover(const fs::path& target) {
  std::error_code ec;
  const std::string old_prefix = prefix_beside(target, kOldTag);
  const std::string staging_prefix = prefix_beside(target, kStagingTag);
  std::vector<fs::path> old, staging;
  for (const auto& entry : fs::directory_iterator(target.parent_path(), ec)) {
    const std::string entry_name = entry.path().filename().string();
    if (dead_pid(entry_name, old_prefix)) old.push_back(entry.path());
    if (dead_pid(entry_name, staging_prefix)) staging.push_back(entry.path());
  }
  for (const fs::path& o : old) {
    if (!fs::exists(fs::symlink_status(target, ec))) {
      fs::rename(o, target, ec);
    } else {
      fs::remove_all(o, ec);
    }
  }
  for (const fs::path& s : staging) fs::remove_all(s, ec);
  if (fs::is_directory(target, ec)) {
    for (const auto& entry : fs::directory_iterator(target, ec)) {
      if (dead_pid(entry.path().filename().string(), ".sm7-staging-"))
        fs::remove_all(entry.path(), ec);
    }
  }
}

// The command named by dir's marker, if it has a readable one.
std::optional<std::string> marker_command(const fs::path& dir) {
  std::ifstream in(dir / kOutputMarker);
  if (!in) return std::nullopt;
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  if (j.is_discarded() || !j.is_object() || !j.contains("command") || !j["command"].is_string())
    return std::nullopt;
  return j["command"].get<std::string>();
}

// The nearest part of `path` that exists.
fs::path nearest_existing(fs::path path) {
  std::error_code ec;
  while (!fs::exists(fs::symlink_status(path, ec)) && path != path.parent_path())
    path = path.parent_path();
  return path;
}

}  // namespace

CommitTestHooks& commit_test_hooks() {
  static CommitTestHooks hooks;
  return hooks;
}

void check_output_dir(const fs::path& dir) {
  std::error_code ec;
  const fs::path absolute = fs::absolute(dir, ec);
  const fs::path canonical = fs::weakly_canonical(absolute, ec);
  // A path that cannot be resolved (a name longer than NAME_MAX, a loop of links): the reason.
  if (ec) throw UserError(dir.string() + ": -o: cannot be resolved (" + ec.message() + ")");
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
  const fs::path existing = nearest_existing(absolute);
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

void refuse_replacing(const fs::path& dir, const std::vector<fs::path>& reads) {
  const fs::path target = resolved(dir);
  for (const fs::path& read : reads) {
    if (read.empty() || !is_within(resolved(read), target)) continue;
    throw UserError(
        dir.string() + ": -o: " +
        (resolved(read) == target ? std::string("the folder is ") : "the folder holds ") +
        read.string() +
        ", which this command reads, and the output folder is replaced as a whole "
        "(even with --force): choose another -o folder");
  }
  std::error_code ec;
  const fs::path here = fs::current_path(ec);
  if (!ec && is_within(resolved(here), target)) {
    throw UserError(dir.string() + ": -o: the folder " +
                    (resolved(here) == target ? std::string("is") : "holds") +
                    " the working folder sm7sim runs in, and the output folder is replaced as a "
                    "whole (the shell would be left in a deleted folder): choose a new folder, "
                    "for instance a name inside this one");
  }
}

void claim_output_dir(const fs::path& dir, const std::string& command, bool force,
                      const std::vector<fs::path>& reads) {
  check_output_dir(dir);
  refuse_replacing(dir, reads);
  const fs::path target = resolved(dir);
  std::error_code ec;
  if (fs::is_directory(target.parent_path(), ec)) recover(target);
  if (fs::is_directory(target, ec) && !fs::is_empty(target, ec)) {
    const std::optional<std::string> owner = marker_command(target);
    if (owner != command && !force) {
      throw UserError(dir.string() + ": -o: the folder holds " +
                      (owner ? "the output of sm7sim " + *owner
                             : "files sm7sim " + command + " did not write") +
                      "; choose another -o folder, or pass --force to replace it as a whole "
                      "(everything in it is removed)");
    }
  }
  // The folder is replaced inside its parent.
  const fs::path parent = nearest_existing(target.parent_path());
  if (::access(parent.c_str(), W_OK | X_OK) != 0) {
    throw UserError(dir.string() + ": -o: " + parent.string() +
                    " cannot be written (no permission), and the output folder is replaced in it");
  }
}

StagedOutput::StagedOutput(const fs::path& dir, std::string command)
    : dir_(dir), target_(resolved(dir)), command_(std::move(command)) {
  std::error_code ec;
  fs::create_directories(target_.parent_path(), ec);
  if (ec || !fs::is_directory(target_.parent_path())) {
    throw UserError(dir_.string() + ": cannot create the output folder (" + ec.message() + ")");
  }
  recover(target_);
  staging_ = beside(target_, kStagingTag, ::getpid());
  fs::remove_all(staging_, ec);
  fs::create_directory(staging_, ec);
  if (ec) throw UserError(dir_.string() + ": cannot be written (" + ec.message() + ")");
}

StagedOutput::~StagedOutput() {
  std::error_code ec;
  fs::remove_all(staging_, ec);  // the new output if not committed, the old one if it was
}

fs::path StagedOutput::stage(const std::string& name) {
  const fs::path path = staging_ / name;
  std::error_code ec;
  fs::create_directories(path.parent_path(), ec);
  return path;
}

void StagedOutput::write_text(const std::string& name, const std::string& text) {
  write_whole(stage(name), text.data(), text.size(), dir_ / name);
}

void StagedOutput::write_bytes(const std::string& name, const std::vector<std::uint8_t>& bytes) {
  write_whole(stage(name), reinterpret_cast<const char*>(bytes.data()), bytes.size(), dir_ / name);
}

void StagedOutput::commit() {
  write_text(kOutputMarker, output_marker_text(command_));
  at(CommitPoint::kStaged);
  const auto fail = [&](const std::string& why) {
    throw UserError(dir_.string() + ": cannot be replaced by the new output (" + why + ")");
  };
  std::error_code ec;
  if (!fs::exists(fs::symlink_status(target_, ec))) {
    fs::rename(staging_, target_, ec);
    if (ec) fail(ec.message());
    return;
  }
  // The new folder in place in one step; the staging name then holds the old one.
  fs::path old = staging_;
  bool exchanged = false;
  if (!commit_test_hooks().no_exchange) {
    if (::renameat2(AT_FDCWD, staging_.c_str(), AT_FDCWD, target_.c_str(), RENAME_EXCHANGE) == 0) {
      exchanged = true;
    } else if (errno != EINVAL && errno != ENOSYS && errno != EOPNOTSUPP) {
      fail(std::strerror(errno));
    }
  }
  if (!exchanged) {  // two renames; recover() puts the old folder back after a kill between them
    old = beside(target_, kOldTag, ::getpid());
    fs::remove_all(old, ec);
    fs::rename(target_, old, ec);
    if (ec) fail(ec.message());
    at(CommitPoint::kOldMovedAside);
    fs::rename(staging_, target_, ec);
    if (ec) {
      std::error_code back;
      fs::rename(old, target_, back);
      fail(ec.message());
    }
  }
  at(CommitPoint::kSwapped);
  // The old output, one entry first so that a test can stop between.
  fs::directory_iterator entries(old, ec);
  if (!ec && entries != fs::directory_iterator()) {
    fs::remove_all(entries->path(), ec);
    at(CommitPoint::kOldHalfRemoved);
  }
  fs::remove_all(old, ec);
}

std::string output_marker_text(const std::string& command) {
  nlohmann::ordered_json marker;
  marker["written_by"] = "sm7sim";
  marker["command"] = command;
  return marker.dump(2) + "\n";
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
