#include "app/sweep/command.hpp"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <map>
#include <optional>

#include "app/infra/errors.hpp"
#include "app/infra/format.hpp"
#include "app/infra/json_util.hpp"
#include "app/infra/progress.hpp"
#include "app/infra/provenance.hpp"
#include "app/infra/shard.hpp"
#include "app/infra/staged_output.hpp"
#include "app/report/report.hpp"
#include "app/report/run_frames.hpp"
#include "app/rig/trial_pool.hpp"
#include "app/sweep/sweep_point.hpp"
#include "app/sweep/sweep_report.hpp"
#include "app/sweep/sweep_spec.hpp"

namespace sm7::app {
namespace fs = std::filesystem;
namespace {

constexpr const char* kFormat = "sm7sim-sweep-1";

std::string read_whole(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw UserError(path.string() + ": cannot be read");
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// A parameter's value in the files: a number where the text is one, else the text; lists and maps
// as JSON arrays and objects.
Json value_json(const YAML::Node& v) {
  if (v.IsSequence()) {
    Json a = Json::array();
    for (const auto& item : v) a.push_back(value_json(item));
    return a;
  }
  if (v.IsMap()) {
    Json o = Json::object();
    for (const auto& entry : v) o[entry.first.Scalar()] = value_json(entry.second);
    return o;
  }
  if (!v.IsScalar()) return nullptr;
  const std::string& text = v.Scalar();
  double x = 0.0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), x);
  if (ec == std::errc() && end == text.data() + text.size() && std::isfinite(x)) return x;
  return text;
}

// What identifies a sweep: the spec's and the base scenario's text, and its points. Shards of one
// spec write the same; a folder is resumed or merged only under the same.
Json sweep_json(const SweepSpec& spec, const std::vector<SweepPoint>& points) {
  Json d;
  d["format"] = kFormat;
  d["name"] = spec.name;
  d["spec_file"] = fs::path(spec.file).filename().string();  // not the path: shards run anywhere
  d["scenario_file"] = fs::path(spec.scenario_file).filename().string();
  d["trials"] = spec.trials;
  d["seed"] = seed_json(spec.seed);
  d["parameters"] = Json::array();
  for (const auto& p : spec.parameters) {
    Json keys = Json::array();
    for (const auto& path : p.paths) keys.push_back(path.text);
    d["parameters"].push_back({{"key", p.name}, {"keys", keys}, {"random", p.random}});
  }
  d["points"] = points.size();
  d["spec_text"] = read_whole(spec.file);
  d["scenario_text"] = read_whole(spec.scenario_file);
  return d;
}

Json point_json(const SweepSpec& spec, const SweepPoint& p,
                const std::vector<TrialResult>& trials) {
  Json j;
  j["point"] = p.index;
  j["parameters"] = Json::object();
  for (std::size_t k = 0; k < spec.parameters.size(); ++k)
    j["parameters"][spec.parameters[k].name] = value_json(p.values[k]);
  j["status"] = p.scenario ? "run" : "invalid";
  j["message"] = p.message;
  j["method"] = p.scenario ? p.scenario->method.text() : "";
  if (p.scenario) j.update(target_pixels_json(p.scenario->target_pixels));
  j["trials"] = Json::array();
  for (const auto& t : trials) j["trials"].push_back(trial_json(t));
  return j;
}

bool has_frames(const fs::path& dir, int index) {
  std::error_code ec;
  return fs::is_directory(dir / point_frames_dir(index) / "frames", ec);
}

// Writes the folder's files from its point files and commits it as a whole, with provenance.json
// (and `provenance`'s fields: a resume, a merge's inputs); draws the figure. A point's frames folder
// (--frames) is copied from the folder its point came from (`from`). Returns the results table
// (sweep_files).
std::string commit_sweep(const fs::path& dir, const Json& sweep,
                         const std::map<int, std::string>& points,
                         const std::map<int, fs::path>& from, const SweepOptions& options,
                         const Json& provenance) {
  std::vector<Json> parsed;
  for (const auto& [i, text] : points) parsed.push_back(Json::parse(text));
  const SweepFiles files = sweep_files(sweep, parsed);
  StagedOutput out(dir, kSweepCommand);
  out.write_text(kSweepFile, sweep.dump(2) + "\n");
  for (const auto& [i, text] : points) {
    out.write_text(point_file_name(i), text);
    const auto source = from.find(i);
    if (source == from.end() || !has_frames(source->second, i)) continue;
    std::error_code ec;
    const fs::path target = out.stage(point_frames_dir(i));
    fs::copy(source->second / point_frames_dir(i), target, fs::copy_options::recursive, ec);
    if (ec) {
      throw UserError((source->second / point_frames_dir(i)).string() + ": cannot be copied (" +
                      ec.message() + ")");
    }
  }
  out.write_text(kSweepCsv, files.sweep_csv);
  out.write_text(kSweepSummaryCsv, files.summary_csv);
  out.write_text(kSweepSummaryJson, files.summary_json);
  if (!files.figure_data.empty()) out.write_text(figure_data_file(kSweepFigure), files.figure_data);
  stage_provenance(out, provenance);
  out.commit();
  if (!files.figure_data.empty())
    draw_figures({dir / figure_data_file(kSweepFigure)}, options.figure_formats, dir);
  return files.table;
}

}  // namespace

std::optional<std::string> complete_point(const fs::path& dir, int index) {
  std::error_code ec;
  const fs::path path = dir / point_file_name(index);
  if (!fs::is_regular_file(path, ec)) return std::nullopt;
  std::string text = read_whole(path);
  try {
    const Json j = Json::parse(text);
    if (j.at("point").get<int>() != index) return std::nullopt;
  } catch (const std::exception&) {
    return std::nullopt;
  }
  return text;
}

Json read_sweep_file(const fs::path& dir) {
  const fs::path path = dir / kSweepFile;
  std::error_code ec;
  if (!fs::is_regular_file(path, ec))
    throw UserError(dir.string() + ": not a sweep folder (no " + kSweepFile + ")");
  try {
    Json j = Json::parse(read_whole(path));
    if (j.value("format", "") != kFormat) throw std::runtime_error("format");
    return j;
  } catch (const std::exception&) {
    throw UserError(path.string() + ": not a sweep file of this version (expected format " +
                    kFormat + ")");
  }
}

std::string point_file_name(int index) {
  char name[32];
  std::snprintf(name, sizeof(name), "%s/%06d.json", kPointsDir, index);
  return name;
}

std::string point_frames_dir(int index) {
  char name[32];
  std::snprintf(name, sizeof(name), "%s/%06d", kPointsDir, index);
  return name;
}

std::vector<int> parse_frames_points(const std::string& text) {
  std::vector<int> points;
  std::size_t at = 0;
  while (true) {
    const std::size_t comma = text.find(',', at);
    const std::string item = text.substr(at, comma == std::string::npos ? comma : comma - at);
    int v = -1;
    const auto [end, ec] = std::from_chars(item.data(), item.data() + item.size(), v);
    if (item.empty() || ec != std::errc() || end != item.data() + item.size() || v < 0) {
      throw UserError(
          "--frames: expected point indices (whole numbers >= 0) separated by commas, "
          "e.g. 3,7; got '" +
          text + "'");
    }
    if (std::find(points.begin(), points.end(), v) != points.end()) {
      throw UserError("--frames: point " + item + " given twice in '" + text + "'");
    }
    points.push_back(v);
    if (comma == std::string::npos) break;
    at = comma + 1;
  }
  return points;
}

int run_sweep(const std::string& spec_path, const std::string& out_dir,
              const SweepOptions& options) {
  check_output_dir(out_dir);
  SweepSpec spec = load_sweep_spec(spec_path);
  if (options.trials) {
    if (*options.trials < 1 || *options.trials > kMaxSweepTrials) {
      throw UserError("--trials: expected a whole number in [1, " +
                      std::to_string(kMaxSweepTrials) + "], got " +
                      std::to_string(*options.trials));
    }
    spec.trials = *options.trials;
  }
  const SweepBase base = load_sweep_base(spec);
  add_provenance_seed("spec", spec.seed);
  add_provenance_seed("scenario", base.scenario.seed);
  std::vector<SweepPoint> points;
  for (const auto& values : sweep_points(spec)) points.push_back(make_point(spec, base, values));
  const Json sweep = sweep_json(spec, points);
  check_shard_fits(options.shard, static_cast<int>(points.size()), "point", spec_path);
  for (int i : options.frames) {
    if (i >= static_cast<int>(points.size())) {
      throw UserError("--frames: point " + std::to_string(i) + " is not a point of " + spec_path +
                      " (its points are 0.." + std::to_string(points.size() - 1) + ")");
    }
    if (!points[i].scenario) {
      throw UserError("--frames: point " + std::to_string(i) + " of " + spec_path +
                      " is invalid (" + points[i].message + "): it has no trial to draw");
    }
  }
  const auto wants_frames = [&](int i) {
    return std::find(options.frames.begin(), options.frames.end(), i) != options.frames.end();
  };

  // The folder: this sweep's own (resumed), or new. Nothing is written before every check.
  const fs::path dir(out_dir);
  claim_output_dir(dir, kSweepCommand, options.force, {spec_path, spec.scenario_file});
  std::error_code ec;
  if (fs::exists(dir / kSweepFile, ec) && read_whole(dir / kSweepFile) != sweep.dump(2) + "\n") {
    if (!options.force) {
      // The same sweep but for its trials: say so (a resume takes the trials the folder was made with).
      Json there = read_sweep_file(dir), here = sweep;
      if (there.value("trials", 0) != spec.trials) {
        const int made = there.value("trials", 0);
        there.erase("trials"), here.erase("trials");
        if (there == here) {
          throw UserError(out_dir + ": holds this sweep made with " + counted(made, "trial") +
                          " per point, this run asks for " + std::to_string(spec.trials) +
                          " (the spec's trials or --trials); resume it with the same count, write "
                          "this one to another -o folder, or pass --force to replace it");
        }
      }
      throw UserError(out_dir + ": holds a sweep of another spec or base scenario (its " +
                      std::string(kSweepFile) +
                      " differs); write this one to another -o folder, or pass --force to "
                      "replace it");
    }
  }
  if (options.force && fs::exists(dir, ec) &&
      (!fs::exists(dir / kSweepFile, ec) || read_whole(dir / kSweepFile) != sweep.dump(2) + "\n")) {
    fs::remove_all(dir, ec);  // --force: the folder is replaced as a whole
  }
  const Json earlier_run = read_provenance(dir);  // a resumed folder's last complete run
  // The marker first: a folder killed at any later point is this command's own.
  fs::create_directories(dir, ec);
  if (ec) throw UserError(out_dir + ": cannot be written (" + ec.message() + ")");
  write_file_atomically(dir / kOutputMarker, output_marker_text(kSweepCommand));
  fs::create_directories(dir / kPointsDir, ec);
  if (ec) throw UserError(out_dir + ": cannot be written (" + ec.message() + ")");
  write_file_atomically(dir / kSweepFile, sweep.dump(2) + "\n");

  // Resume: keep the complete points of this shard, make the rest.
  std::map<int, std::string> done;
  std::vector<int> pending;
  for (const SweepPoint& p : points) {
    if (!options.shard.owns(p.index)) continue;
    auto text = complete_point(dir, p.index);
    // A point chosen by --frames is complete with its frames only (else it is made again: a trial
    // depends only on its seed, so its file comes out the same).
    if (text && (!wants_frames(p.index) || has_frames(dir, p.index))) {
      done.emplace(p.index, std::move(*text));
    } else {
      pending.push_back(p.index);
    }
  }
  const int resumed = static_cast<int>(done.size());
  std::vector<Scenario> scenarios;
  std::vector<int> scenario_point;  // scenarios[k] is point scenario_point[k]
  std::vector<TrialTask> tasks;
  for (int i : pending) {
    const SweepPoint& p = points[i];
    if (!p.scenario) {  // invalid: recorded with the loader's message, nothing to run
      const std::string text = point_json(spec, p, {}).dump(1) + "\n";
      write_file_atomically(dir / point_file_name(i), text);
      done.emplace(i, text);
      continue;
    }
    scenarios.push_back(*p.scenario);
    scenario_point.push_back(i);
    for (int t = 0; t < spec.trials; ++t)
      tasks.push_back({static_cast<int>(scenarios.size()) - 1, t});
  }
  const auto start = std::chrono::steady_clock::now();
  Progress progress("sweep " + spec.name, static_cast<int>(tasks.size()));
  std::map<int, std::vector<TrialResult>> arrived;  // scenario -> its trials so far
  std::map<int, std::vector<TrialResult>> to_draw;  // point -> its trials, for --frames
  int trials_done = 0;
  std::vector<TrialResult> failed;  // the trials whose method failed, for stderr
  run_trial_tasks_each(scenarios, tasks, options.jobs, [&](int task, TrialResult r) {
    const TrialTask& t = tasks[task];
    if (r.status == controller::LoopStatus::kMethodFailed) failed.push_back(r);
    auto& trials = arrived[t.scenario];
    trials.push_back(std::move(r));
    progress.update(++trials_done, "point " + std::to_string(scenario_point[t.scenario]) +
                                       " trial " + std::to_string(t.trial));
    if (static_cast<int>(trials.size()) == spec.trials) {
      std::sort(trials.begin(), trials.end(),
                [](const TrialResult& a, const TrialResult& b) { return a.trial < b.trial; });
      const int i = scenario_point[t.scenario];
      if (wants_frames(i)) {
        to_draw.emplace(i, std::move(trials));  // its file after its frames, below
      } else {
        const std::string text = point_json(spec, points[i], trials).dump(1) + "\n";
        write_file_atomically(dir / point_file_name(i), text);  // the point is the unit of resume
        done.emplace(i, text);
      }
      arrived.erase(t.scenario);
    }
  });
  progress.finish();
  std::cerr << method_failures_text(failed);
  // --frames: trial 0 of each chosen point drawn in this process, its folder committed whole, then
  // the point's file: a kill in between leaves the point to be made again.
  for (const auto& [i, trials] : to_draw) {
    StagedOutput frames(dir / point_frames_dir(i), kSweepCommand);
    write_trial0_frames(frames, *points[i].scenario, trials.at(0));
    frames.commit();
    const std::string text = point_json(spec, points[i], trials).dump(1) + "\n";
    write_file_atomically(dir / point_file_name(i), text);
    done.emplace(i, text);
  }
  std::map<int, fs::path> from;
  for (const auto& [i, text] : done) from.emplace(i, dir);
  Json provenance = Json::object();
  if (resumed > 0)
    provenance["resumed"] = {{"points_already_complete", resumed}, {"earlier_run", earlier_run}};
  const std::string table = commit_sweep(dir, sweep, done, from, options, provenance);
  // The whole time: the trials, the files and the figure.
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  int invalid = 0;
  for (const auto& p : points) invalid += p.scenario ? 0 : 1;
  std::cout << "sweep " << spec.name;
  if (options.shard.count > 1)
    std::cout << ", shard " << options.shard.index << "/" << options.shard.count;
  std::cout << ": " << counted(static_cast<long long>(points.size()), "point") << " (" << invalid
            << " invalid) x " << counted(spec.trials, "trial") << "; "
            << counted(static_cast<long long>(pending.size()), "point") << " made now, " << resumed
            << " already complete, " << counted(static_cast<long long>(tasks.size()), "trial")
            << " in " << fixed(seconds, 1) << " s (figures included)\n"
            << table << "results in " << out_dir << "\n";
  return 0;
}

int run_sweep_merge(const std::vector<std::string>& dirs, const std::string& out_dir,
                    const SweepOptions& options) {
  if (dirs.empty()) throw UserError("sweep-merge: expected at least one sweep folder");
  check_output_dir(out_dir);
  check_distinct_folders(dirs, "sweep-merge");
  std::optional<Json> sweep;
  std::string first;
  std::map<int, std::string> points;
  std::map<int, fs::path> from;  // the folder each point came from (its frames too)
  for (const auto& d : dirs) {
    const Json here = read_sweep_file(d);
    if (!sweep) {
      sweep = here, first = d;
    } else if (here != *sweep) {
      throw UserError(d + ": a sweep of another spec or base scenario than " + first + " (their " +
                      kSweepFile + " differ); only shards of one sweep merge");
    }
    const int n = here.at("points").get<int>();
    for (int i = 0; i < n; ++i) {
      if (auto text = complete_point(d, i)) {
        if (const auto seen = from.find(i); seen != from.end()) {
          throw UserError("sweep-merge: " + d + " and " + seen->second.string() +
                          " both hold point " + std::to_string(i) +
                          " (the same shard twice, or shards of two splits); give each point's "
                          "shard once");
        }
        points.emplace(i, std::move(*text));
        from.emplace(i, d);
      }
    }
  }
  const int n = sweep->at("points").get<int>();
  if (static_cast<int>(points.size()) != n) {
    int missing = 0;
    while (points.count(missing)) ++missing;
    throw UserError(
        "sweep-merge: " + std::to_string(n - points.size()) + " of " + std::to_string(n) +
        " points are missing from the folders given (the first: " + std::to_string(missing) +
        "); make or finish the missing shards (a run resumes) and merge again");
  }
  claim_output_dir(out_dir, kSweepCommand, options.force,
                   std::vector<fs::path>(dirs.begin(), dirs.end()));
  Json inputs = Json::array();
  for (const auto& d : dirs) inputs.push_back({{"folder", d}, {"provenance", read_provenance(d)}});
  const std::string table =
      commit_sweep(out_dir, *sweep, points, from, options, {{"inputs", inputs}});
  std::cout << "merged " << dirs.size() << " folders: " << n << " points\n"
            << table << "results in " << out_dir << "\n";
  return 0;
}

}  // namespace sm7::app
