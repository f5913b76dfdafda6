#include "app/infra/work_status.hpp"

#include <signal.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>

#include "app/infra/format.hpp"

namespace sm7::app {
namespace fs = std::filesystem;

namespace {

constexpr const char* kStatusFormat = "sm7sim-status-1";

std::string shard_text(const Shard& s) {
  return std::to_string(s.index) + "/" + std::to_string(s.count);
}

bool same_folder(const std::string& a, const std::string& b) {
  std::error_code ec;
  return fs::weakly_canonical(a, ec) == fs::weakly_canonical(b, ec);
}

// A folder for shard k of n, named after a given shard's folder: its K replaced by k where the name
// holds it once as a number, else "<name>-shard<k>" beside it.
// "out/s0/" -> "out/s0"
fs::path without_slash(const std::string& folder) {
  fs::path path(folder);
  return path.filename().empty() ? path.parent_path() : path;
}

std::string guess_shard_folder(const FolderStatus& given, int k) {
  const fs::path path = without_slash(given.folder);
  const std::string name = path.filename().string();
  const std::string from = std::to_string(given.shard->index);
  std::vector<std::size_t> at;
  for (std::size_t i = 0; i < name.size();) {
    if (!std::isdigit(static_cast<unsigned char>(name[i]))) {
      ++i;
      continue;
    }
    std::size_t j = i;
    while (j < name.size() && std::isdigit(static_cast<unsigned char>(name[j]))) ++j;
    if (name.substr(i, j - i) == from) at.push_back(i);
    i = j;
  }
  const std::string guessed =
      at.size() == 1 ? name.substr(0, at[0]) + std::to_string(k) + name.substr(at[0] + from.size())
                     : name + "-shard" + std::to_string(k);
  return (path.parent_path() / guessed).string();
}

struct Judged {
  std::string state;         // done, unfinished, running, stale
  std::optional<int> owned;  // units the folder owns (nullopt: its shard is not known)
  int done = 0, missing = 0, failed = 0;
  std::string command;      // "" when none
  bool inferred = false;    // the shard inferred from its samples
  bool other_spec = false;  // stale as another spec's, or as a folder or shard given twice
};

}  // namespace

bool process_running(long pid) {
  if (pid <= 0) return false;
  return ::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM;
}

std::optional<long> trailing_pid(const std::string& name) {
  const std::size_t dash = name.find_last_of('-');
  if (dash == std::string::npos || dash + 1 >= name.size() || dash + 1 + 9 < name.size())
    return std::nullopt;
  const std::string digits = name.substr(dash + 1);
  if (digits.find_first_not_of("0123456789") != std::string::npos) return std::nullopt;
  return std::stol(digits);
}

namespace {

// The folder a recorded run worked in: dir's absolute path less the -o value it was given (nullopt:
// no record, an absolute -o, or the folder has moved since).
std::optional<fs::path> working_folder(const fs::path& dir, const Json& options) {
  if (!options.contains("--out") || !options.at("--out").is_string()) return std::nullopt;
  std::error_code ec;
  fs::path here = fs::absolute(dir, ec).lexically_normal();
  const fs::path out = fs::path(options.at("--out").get<std::string>()).lexically_normal();
  if (out.is_absolute()) return std::nullopt;
  std::vector<fs::path> parts(out.begin(), out.end());
  while (!parts.empty() && parts.back().empty()) parts.pop_back();  // "out/" ends in an empty part
  if (here.filename().empty()) here = here.parent_path();
  for (auto it = parts.rbegin(); it != parts.rend(); ++it) {
    if (*it == ".") continue;
    if (*it == ".." || here.filename() != *it) return std::nullopt;
    here = here.parent_path();
  }
  return here;
}

}  // namespace

std::optional<fs::path> recorded_spec_path(const fs::path& dir, const Json& provenance) {
  if (!provenance.is_object() || !provenance.contains("options")) return std::nullopt;
  const Json& options = provenance.at("options");
  if (options.contains("spec") && options.at("spec").is_string()) {
    const fs::path spec = options.at("spec").get<std::string>();
    if (spec.is_absolute()) return spec;
    const auto cwd = working_folder(dir, options);
    if (!cwd) return std::nullopt;
    return (*cwd / spec).lexically_normal();
  }
  // A merge: the spec of its first input that records one.
  if (!provenance.contains("inputs") || !provenance.at("inputs").is_array()) return std::nullopt;
  const auto cwd = working_folder(dir, options);
  for (const Json& input : provenance.at("inputs")) {
    if (!input.is_object() || !input.contains("folder") || !input.at("folder").is_string())
      continue;
    const fs::path folder = input.at("folder").get<std::string>();
    if (!folder.is_absolute() && !cwd) continue;
    const fs::path at = folder.is_absolute() ? folder : *cwd / folder;
    if (auto spec = recorded_spec_path(at, input.value("provenance", Json(nullptr)))) return spec;
  }
  return std::nullopt;
}

void count_temporary(FolderStatus& f, const std::string& name) {
  const auto pid = trailing_pid(name);
  if (pid && process_running(*pid)) {
    if (std::find(f.running.begin(), f.running.end(), *pid) == f.running.end())
      f.running.push_back(*pid);
  } else {
    ++f.interrupted;
  }
}

bool all_digits(const std::string& s) {
  return !s.empty() &&
         std::all_of(s.begin(), s.end(), [](unsigned char c) { return std::isdigit(c); });
}

RunRecord read_run_record(FolderStatus& f, const fs::path& dir, const Json& provenance,
                          const std::string& spec_file) {
  RunRecord r;
  if (provenance.is_object()) r.options = provenance.value("options", Json::object());
  const std::string command = provenance.is_object() ? provenance.value("command", "") : "";
  if (command == f.merge_command) {
    f.merged = true;
    f.shard = Shard{0, 1};
  } else if (command == f.run_command) {
    const Json shard = r.options.value("--shard", Json(nullptr));
    f.shard = shard.is_string() ? parse_shard(shard.get<std::string>(), f.units) : Shard{0, 1};
  }
  f.spec = spec_file;
  if (r.options.contains("spec") && r.options.at("spec").is_string())
    f.spec = r.options.at("spec").get<std::string>();
  if (const auto path = recorded_spec_path(dir, provenance)) {
    std::error_code ec;
    if (fs::is_regular_file(*path, ec)) {
      f.spec = path_for_commands(*path);
      f.spec_found = true;
      r.spec_path = *path;
    }
  }
  return r;
}

std::string path_for_commands(const fs::path& path) {
  std::error_code ec;
  const fs::path relative = fs::proximate(path, ec);
  if (!ec && !relative.empty() && *relative.begin() != "..") return relative.string();
  return fs::absolute(path, ec).lexically_normal().string();
}

std::string shell_word(const std::string& word) {
  const bool plain = !word.empty() && word.find_first_not_of(
                                          "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz"
                                          "0123456789_./-=:+,@%") == std::string::npos;
  if (plain) return word;
  std::string q = "'";
  for (char c : word) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

WorkStatus judge_work(std::vector<FolderStatus> folders) {
  WorkStatus out;
  if (folders.empty()) return out;
  const FolderStatus& ref = folders.front();
  // Folders of another spec than the first, and the same folder or shard twice, are stale.
  for (std::size_t i = 1; i < folders.size(); ++i) {
    FolderStatus& f = folders[i];
    if (f.kind != ref.kind || f.identity != ref.identity) {
      f.stale = "made from another spec than " + ref.folder + " (" + f.kind + " " + f.name + ")";
      continue;
    }
    for (std::size_t j = 0; j < i && f.stale.empty(); ++j) {
      if (same_folder(f.folder, folders[j].folder))
        f.stale = "the same folder as " + folders[j].folder;
    }
  }
  const auto in_spec = [&](const FolderStatus& f) {
    return f.kind == ref.kind && f.identity == ref.identity;
  };
  // A folder whose run recorded no spec (it did not finish) is made with the spec the others name.
  for (auto& f : folders) {
    if (f.spec_found) continue;
    for (const auto& g : folders)
      if (g.spec_found && g.kind == f.kind && g.identity == f.identity) {
        f.spec = g.spec;
        break;
      }
  }
  // The shard count: the first sharded folder's; a folder split otherwise is stale.
  int n = 0;
  for (const auto& f : folders) {
    if (in_spec(f) && f.stale.rfind("the same", 0) != 0 && f.shard && f.shard->count > 1) {
      n = f.shard->count;
      break;
    }
  }
  std::vector<Judged> judged(folders.size());
  for (std::size_t i = 0; i < folders.size(); ++i) {
    FolderStatus& f = folders[i];
    if (!in_spec(f) || f.stale.rfind("the same", 0) == 0) continue;
    // A run that did not finish has not recorded its shard: its samples tell it, when the others
    // give N and they all fall in one shard.
    std::vector<int> held = f.complete;
    held.insert(held.end(), f.failed.begin(), f.failed.end());
    if (!f.shard && n > 1 && !held.empty()) {
      const int k = held.front() % n;
      if (std::all_of(held.begin(), held.end(), [&](int u) { return u % n == k; })) {
        f.shard = Shard{k, n};
        judged[i].inferred = true;
      }
    }
    if (f.stale.empty() && f.shard && f.shard->count > 1 && n > 1 && f.shard->count != n) {
      f.stale = "split into " + std::to_string(f.shard->count) +
                " shards, the folders before it into " + std::to_string(n);
    }
    for (std::size_t j = 0; j < i && f.stale.empty(); ++j) {
      const FolderStatus& g = folders[j];
      if (in_spec(g) && g.stale.rfind("the same", 0) != 0 && f.shard && g.shard &&
          f.shard->count > 1 && f.shard->index == g.shard->index &&
          f.shard->count == g.shard->count)
        f.stale = "the same shard " + shard_text(*f.shard) + " as " + g.folder;
    }
  }

  const auto run_line = [&](const FolderStatus& f, std::optional<Shard> shard,
                            const std::string& dir, bool force) {
    std::string line = "sm7sim ";
    line.append(f.run_command).append(" ").append(shell_word(f.spec));
    line.append(" -o ").append(shell_word(dir));
    for (const auto& o : f.run_options) line.append(" ").append(shell_word(o));
    if (shard && shard->count > 1) line.append(" --shard ").append(shard_text(*shard));
    if (!shard && n > 1) line.append(" --shard K/N");  // not recorded, not inferred
    if (force) line.append(" --force");
    return line;
  };

  std::vector<std::string> commands;
  std::set<int> done_units, failed_units;
  std::optional<std::size_t> whole;  // a complete unsharded or merged folder
  bool any_stale = false, any_running = false;
  for (std::size_t i = 0; i < folders.size(); ++i) {
    const FolderStatus& f = folders[i];
    Judged& j = judged[i];
    if (f.shard) {
      int owned = 0;
      for (int u = 0; u < f.total; ++u) owned += f.shard->owns(u) ? 1 : 0;
      j.owned = owned;
    }
    j.done = static_cast<int>(f.complete.size());
    j.failed = static_cast<int>(f.failed.size());
    if (j.owned) j.missing = std::max(0, *j.owned - j.done - j.failed);
    const bool other_spec = j.other_spec =
        !in_spec(f) || f.stale.rfind("the same", 0) == 0 || f.stale.rfind("split into", 0) == 0;
    if (!f.stale.empty()) {
      j.state = "stale";
      any_stale = true;
      // A folder of this spec whose spec file has changed since: made again, replacing it.
      // (a merged one by the merge below, once its shards are made again).
      if (!other_spec && !f.merged) j.command = run_line(f, f.shard, f.folder, true);
      continue;
    }
    for (int u : f.complete) done_units.insert(u);
    for (int u : f.failed) failed_units.insert(u);
    if (!f.running.empty()) {
      j.state = "running";
      any_running = true;
    } else if (f.shard && f.committed && j.missing == 0 && j.failed == 0) {
      j.state = "done";
      if (f.shard->count == 1 && !whole) whole = i;
    } else {
      j.state = "unfinished";
      j.command = run_line(f, f.shard, f.folder, false);
    }
  }
  for (int u : done_units) failed_units.erase(u);

  // The shards absent from the folders given, and the merge.
  std::vector<int> missing_shards;
  std::vector<std::pair<int, std::string>> shard_dirs;  // K -> folder, for the merge
  std::string merged_dir;
  bool merged_stale = false;
  for (std::size_t i = 0; i < folders.size(); ++i) {
    const FolderStatus& f = folders[i];
    if (judged[i].other_spec) continue;
    if (f.shard && f.shard->count > 1) shard_dirs.emplace_back(f.shard->index, f.folder);
    if (f.merged && merged_dir.empty()) {
      merged_dir = f.folder;
      merged_stale = !f.stale.empty();
    }
  }
  const FolderStatus* first_shard = nullptr;
  for (const auto& f : folders) {
    if (in_spec(f) && f.shard && f.shard->count == n) {
      first_shard = &f;
      break;
    }
  }
  std::vector<std::string> missing_commands;
  if (n > 1 && first_shard) {
    for (int k = 0; k < n; ++k) {
      if (std::any_of(shard_dirs.begin(), shard_dirs.end(),
                      [&](const auto& s) { return s.first == k; }))
        continue;
      missing_shards.push_back(k);
      const std::string dir = guess_shard_folder(*first_shard, k);
      shard_dirs.emplace_back(k, dir);
      missing_commands.push_back(run_line(*first_shard, Shard{k, n}, dir, false));
    }
  }
  std::sort(shard_dirs.begin(), shard_dirs.end());
  std::string merge_line;
  if (!whole && n > 1 && first_shard) {
    std::string target = merged_dir;
    if (target.empty()) {
      target = (without_slash(first_shard->folder).parent_path() / ref.name).string();
      for (const auto& f : folders)
        if (same_folder(f.folder, target)) target += "-merged";
    }
    merge_line = "sm7sim " + ref.merge_command;
    for (const auto& [k, dir] : shard_dirs) merge_line += " " + shell_word(dir);
    merge_line.append(" -o ").append(shell_word(target));
    if (merged_stale) merge_line.append(" --force");
  }

  const bool complete = whole.has_value() && !any_stale && !any_running;
  out.exit_code = complete ? 0 : 3;

  // The commands, in the order to run them: the folders to finish, the absent shards, the merge.
  if (!whole) {
    for (std::size_t i = 0; i < folders.size(); ++i)
      if (!judged[i].command.empty()) commands.push_back(judged[i].command);
    for (const auto& c : missing_commands) commands.push_back(c);
    if (!merge_line.empty()) commands.push_back(merge_line);
  } else {
    for (std::size_t i = 0; i < folders.size(); ++i)
      if (judged[i].state == "stale" && !judged[i].command.empty())
        commands.push_back(judged[i].command);
  }

  // Text.
  std::ostringstream t;
  const int total = ref.total;
  const int done_all = static_cast<int>(done_units.size());
  const int failed_all = static_cast<int>(failed_units.size());
  t << ref.kind << " " << ref.name << " ("
    << counted(total, ref.units.substr(0, ref.units.size() - 1));
  if (n > 1) t << ", " << n << " shards";
  t << "): ";
  if (whole) {
    t << "done, every " << ref.units.substr(0, ref.units.size() - 1) << " in "
      << folders[*whole].folder;
  } else {
    t << done_all << " of " << total << " " << ref.units << " done, " << (total - done_all)
      << " missing";
    if (failed_all > 0) t << " (" << failed_all << " failed)";
    t << "; not merged";
  }
  t << "\n";
  std::size_t width = 0;
  for (const auto& f : folders) width = std::max(width, f.folder.size());
  for (std::size_t i = 0; i < folders.size(); ++i) {
    const FolderStatus& f = folders[i];
    const Judged& j = judged[i];
    std::string label = f.merged ? "merged" : f.shard ? "shard " + shard_text(*f.shard) : "shard ?";
    if (f.shard && f.shard->count == 1 && !f.merged) label = "unsharded";
    if (j.inferred) label += " (from its " + f.units + ")";
    t << "  " << f.folder << std::string(width - f.folder.size(), ' ') << "  ";
    if (j.state == "stale" && !in_spec(f)) {
      t << "stale: " << f.stale << "\n";
      continue;
    }
    t << label << "  " << j.state << (j.state == "stale" ? " (" : ": ") << j.done;
    if (j.owned) t << " of " << *j.owned;
    t << " " << f.units;
    if (j.state == "stale") {
      t << "): " << f.stale << "\n";
      continue;
    }
    if (j.missing > 0) t << ", " << j.missing << " missing";
    if (j.failed > 0) t << ", " << j.failed << " failed";
    if (!f.running.empty()) t << "; being written now (pid " << f.running.front() << ")";
    if (f.interrupted > 0)
      t << "; " << counted(f.interrupted, "write") << " a killed run left (resume clears them)";
    if (!f.shard && !j.inferred)
      t << "; its shard is not recorded (the run that made it did not finish)";
    t << "\n";
  }
  for (int k : whole ? std::vector<int>{} : missing_shards)
    t << "  shard " << k << "/" << n << " missing: no folder given\n";
  if (!commands.empty()) {
    t << "to finish:\n";
    for (const auto& c : commands) t << "  " << c << "\n";
  } else if (any_running) {
    t << "a run is writing it: ask again when it ends\n";
  }
  out.text = t.str();

  // JSON (fields: docs/datasets.md).
  Json j;
  j["format"] = kStatusFormat;
  j["kind"] = ref.kind;
  j["name"] = ref.name;
  j["units"] = ref.units;
  j["total"] = total;
  j["shards"] = n > 1 ? Json(n) : Json(nullptr);
  j["folders"] = Json::array();
  for (std::size_t i = 0; i < folders.size(); ++i) {
    const FolderStatus& f = folders[i];
    const Judged& s = judged[i];
    Json running = Json::array();
    for (long pid : f.running) running.push_back(pid);
    j["folders"].push_back({{"folder", f.folder},
                            {"kind", f.kind},
                            {"name", f.name},
                            {"state", s.state},
                            {"shard", f.shard ? Json(shard_text(*f.shard)) : Json(nullptr)},
                            {"shard_inferred", s.inferred},
                            {"merged", f.merged},
                            {"committed", f.committed},
                            {"owned", s.owned ? Json(*s.owned) : Json(nullptr)},
                            {"done", s.done},
                            {"missing", s.missing},
                            {"failed", s.failed},
                            {"running_pids", running},
                            {"interrupted_writes", f.interrupted},
                            {"stale", f.stale.empty() ? Json(nullptr) : Json(f.stale)},
                            {"command", s.command.empty() ? Json(nullptr) : Json(s.command)}});
  }
  j["missing_shards"] = missing_shards;
  j["in_all"] = {{"done", done_all}, {"missing", total - done_all}, {"failed", failed_all}};
  j["merged_folder"] = whole ? Json(folders[*whole].folder) : Json(nullptr);
  j["complete"] = complete;
  j["commands"] = commands;
  j["exit_code"] = out.exit_code;
  out.json = j;
  return out;
}

}  // namespace sm7::app
