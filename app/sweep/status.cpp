#include "app/sweep/status.hpp"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <iterator>

#include "app/infra/errors.hpp"
#include "app/infra/provenance.hpp"
#include "app/sweep/command.hpp"
#include "app/sweep/sweep_report.hpp"
#include "app/sweep/sweep_spec.hpp"

namespace sm7::app {
namespace fs = std::filesystem;

namespace {

std::optional<std::string> text_of(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// What changed of the spec file and its base scenario since the folder was made ("": nothing).
std::string changed_since(const fs::path& spec, const Json& sweep) {
  if (text_of(spec) != sweep.value("spec_text", "")) return spec.string() + " has changed since";
  try {
    const SweepSpec now = load_sweep_spec(spec.string());
    if (text_of(now.scenario_file) != sweep.value("scenario_text", ""))
      return now.scenario_file + " (the base scenario) has changed since";
  } catch (const UserError& e) {
    return spec.string() + " no longer loads (" + e.what() + ")";
  }
  return "";
}

}  // namespace

FolderStatus sweep_folder_status(const fs::path& dir) {
  const Json sweep = read_sweep_file(dir);  // UserError: not a sweep folder
  FolderStatus f;
  f.folder = dir.string();
  f.kind = "sweep";
  f.units = "points";
  f.run_command = "sweep";
  f.merge_command = "sweep-merge";
  f.name = sweep.value("name", "");
  f.identity = sweep.dump();  // shards merge only under the same sweep.json
  f.total = sweep.value("points", 0);
  const Json provenance = read_provenance(dir);
  std::error_code ec;
  f.committed = !provenance.is_null() && fs::is_regular_file(dir / kSweepCsv, ec);
  const RunRecord run = read_run_record(f, dir, provenance, sweep.value("spec_file", "SPEC"));
  const Json& options = run.options;
  if (run.spec_path) f.stale = changed_since(*run.spec_path, sweep);
  f.run_options = {"--trials", std::to_string(sweep.value("trials", 1))};
  const Json frames = options.value("--frames", Json(nullptr));
  if (frames.is_string()) f.run_options.insert(f.run_options.end(), {"--frames", frames});

  // Point files, their temporaries (NNNNNN.json.tmp-PID) and the frames' staging folders.
  for (const auto& e : fs::directory_iterator(dir / kPointsDir, ec)) {
    const std::string name = e.path().filename().string();
    if (name.find(".tmp-") != std::string::npos ||
        name.find(".sm7-staging-") != std::string::npos ||
        name.find(".sm7-old-") != std::string::npos) {
      count_temporary(f, name);
    } else if (name.size() == 11 && name.compare(6, 5, ".json") == 0 &&
               all_digits(name.substr(0, 6))) {
      const int index = std::stoi(name.substr(0, 6));
      if (index >= f.total) continue;
      (complete_point(dir, index) ? f.complete : f.failed).push_back(index);
    }
  }
  // A commit under way or killed: .NAME.sm7-staging-PID, .NAME.sm7-old-PID beside the folder, and
  // the folder's own files' temporaries.
  const fs::path absolute = fs::absolute(dir, ec).lexically_normal();
  const fs::path parent =
      absolute.filename().empty() ? absolute.parent_path().parent_path() : absolute.parent_path();
  const std::string own = absolute.filename().empty() ? absolute.parent_path().filename().string()
                                                      : absolute.filename().string();
  for (const auto& e : fs::directory_iterator(parent, ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind("." + own + ".sm7-staging-", 0) == 0 ||
        name.rfind("." + own + ".sm7-old-", 0) == 0)
      count_temporary(f, name);
  }
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    if (e.path().filename().string().find(".tmp-") != std::string::npos)
      count_temporary(f, e.path().filename().string());
  }
  std::sort(f.complete.begin(), f.complete.end());
  std::sort(f.failed.begin(), f.failed.end());
  return f;
}

}  // namespace sm7::app
