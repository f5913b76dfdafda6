#include "app/dataset/command.hpp"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <iostream>
#include <map>
#include <optional>

#include "app/dataset/files.hpp"
#include "app/dataset/reports.hpp"
#include "app/dataset/sample.hpp"
#include "app/dataset/sha256.hpp"
#include "app/infra/errors.hpp"
#include "app/infra/format.hpp"
#include "app/infra/json_util.hpp"
#include "app/infra/process_pool.hpp"
#include "app/infra/progress.hpp"
#include "app/infra/provenance.hpp"
#include "app/infra/shard.hpp"
#include "app/infra/staged_output.hpp"
#include "app/report/figures.hpp"
#include "app/scenario/dataset_spec.hpp"

namespace sm7::app {
namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

namespace {

constexpr const char* kFormat = "sm7sim-dataset-1";

Json dataset_json(const DatasetSpec& spec) {
  Json d;
  d["format"] = kFormat;
  d["name"] = spec.name;
  // SHA-256 of what identifies the spec (its text without the count, and its files): growing
  // `samples` keeps the identity, and so every sample already made.
  d["spec_identity"] = sha256_hex(dataset_spec_identity_text(spec));
  d["spec_file"] =
      fs::path(spec.file).filename().string();  // not the path: shards may run from anywhere
  d["samples"] = spec.samples;
  d["seed"] = seed_json(spec.seed);
  d["occluded_share"] = spec.occluded_share;
  d["cameras"] = Json::array();
  for (const auto& c : spec.scene.cameras) d["cameras"].push_back(c.name);
  return d;
}

std::vector<Json> all_labels(const fs::path& dir, const std::vector<int>& indices) {
  std::vector<Json> labels;
  for (int i : indices) labels.push_back(read_sample_labels(dir, i));
  return labels;
}

// The summary figure from its data, now that every file is in place.
void draw_summary_figure(const fs::path& dir, const DatasetOptions& options) {
  draw_figures({dir / figure_data_file(kDatasetFigure)}, options.figure_formats, dir);
}

void print_summary(const DatasetSummary& s, const fs::path& dir, const Json& dataset,
                   const DatasetOptions& options) {
  std::string figures;
  for (const std::string& format : options.figure_formats)
    figures += std::string(", ") + kDatasetFigure + "." + format;
  std::cout << "detection against the tag's visible fraction ("
            << counted(s.images_with_tag, "image") << " with the tag):\n"
            << s.table
            << "samples with the tag partly or fully hidden in some camera: " << s.occluded_samples
            << " of " << s.samples << ", by an obstacle: " << s.obstacle_samples << " ("
            << (s.samples ? 100.0 * s.obstacle_samples / s.samples : 0.0) << " %, spec "
            << 100.0 * dataset.value("occluded_share", 0.0) << " %)\n"
            << "files in " << dir.string() << ": " << (options.formats.native ? "labels.csv, " : "")
            << (options.formats.coco ? "annotations.json (COCO), " : "")
            << (options.formats.bop ? "bop/ (BOP), " : "") << "summary.csv, summary.json, "
            << figure_data_file(kDatasetFigure) << figures << "\n";
}

// Makes and writes the samples `pending` in `jobs` worker processes; on_done(index) as each is
// written.
void run_dataset_samples(const DatasetSpec& spec, const fs::path& dir,
                         const std::vector<int>& pending, int jobs,
                         const std::function<void(const std::string&)>& on_done) {
  std::optional<vision::TagDetector> detector;  // one per worker process
  SceneCache scenes;                            // the same: its scenes reused from sample to sample
  run_process_pool(
      static_cast<int>(pending.size()), jobs,
      [&](int task) {
        if (!detector) detector.emplace(make_dataset_detector());
        const int index = pending[task];
        SampleFiles sample = make_sample(spec, index, *detector, scenes);
        std::vector<NamedFile> files;
        for (auto& [name, bytes] : sample.images)
          files.emplace_back(name, std::string(bytes.begin(), bytes.end()));
        files.emplace_back(kLabelsFile, sample.labels.dump(1) + "\n");
        write_sample(dir, index, files);
        return std::to_string(index);
      },
      [&](int, const std::string& index) { on_done(index); });
}

}  // namespace

void parse_shard(const std::string& text, DatasetOptions& o) {
  const Shard s = app::parse_shard(text, "samples");
  o.shard = s.index;
  o.shard_count = s.count;
}

void parse_samples(int samples, DatasetOptions& o) {
  if (samples < 1 || samples > kMaxDatasetSamples)
    throw UserError("--samples: expected a number of samples in [1, " +
                    std::to_string(kMaxDatasetSamples) + "], got " + std::to_string(samples));
  o.samples = samples;
}

namespace {

// A folder of this spec that holds samples at or beyond its count is not shrunk: refused, before
// anything is written, so that every folder holds exactly the samples 0 .. samples-1 of its spec.
void refuse_shrinking(const fs::path& dir, const Json& dataset, bool force) {
  std::error_code ec;
  if (force || !fs::is_regular_file(dir / kDatasetFile, ec)) return;
  Json old;
  try {
    old = read_dataset_file(dir);
  } catch (const UserError&) {
    return;  // not a dataset of this spec: prepare_dataset_dir says so
  }
  if (old.value("spec_identity", "") != dataset.at("spec_identity").get<std::string>()) return;
  const std::vector<int> present = scan_samples(dir, false);
  const int samples = dataset.at("samples").get<int>();
  if (!present.empty() && present.back() >= samples) {
    throw UserError(dir.string() + ": holds samples up to " + std::to_string(present.back()) +
                    " of this spec, more than the " + std::to_string(samples) +
                    " asked for; a dataset is grown, never shrunk: write a smaller one (or a "
                    "--samples preview) to another -o folder, or pass --force to replace it");
  }
}

}  // namespace

int run_dataset(const std::string& spec_path, const std::string& out_dir,
                const DatasetOptions& options) {
  check_output_dir(out_dir);
  DatasetSpec spec = load_dataset_spec(spec_path);
  if (options.samples > 0) spec.samples = options.samples;  // --samples: the same samples, fewer
  check_shard_fits({options.shard, options.shard_count}, spec.samples, "sample", spec_path);
  const Json dataset = dataset_json(spec);
  add_provenance_seed("spec", spec.seed);
  const fs::path dir(out_dir);
  std::error_code ec;
  const bool fresh = !fs::exists(dir, ec);
  refuse_shrinking(dir, dataset, options.force);
  prepare_dataset_dir(dir, dataset, options.force, dataset_report_files());
  const Json earlier_run = read_provenance(dir);  // a resumed or grown folder's last complete run

  // Resume: keep the complete samples, make the rest of this shard.
  const std::vector<int> complete = scan_samples(dir, true);
  std::vector<int> pending;
  int resumed = 0;
  const Shard shard{options.shard, options.shard_count};
  for (int i = 0; i < spec.samples; ++i) {
    if (!shard.owns(i)) continue;
    if (std::binary_search(complete.begin(), complete.end(), i)) {
      ++resumed;
    } else {
      pending.push_back(i);
    }
  }
  const int cameras = static_cast<int>(spec.scene.cameras.size());
  const auto start = std::chrono::steady_clock::now();
  Progress progress("dataset " + spec.name, static_cast<int>(pending.size()));
  int done = 0;
  // A run that fails before any sample exists (an impossible draw at sample 0, a full disk) leaves
  // no dataset behind in a folder it created.
  const auto forget_fresh_folder = [&] {
    if (fresh && scan_samples(dir, false).empty()) fs::remove_all(dir, ec);
  };
  try {
    run_dataset_samples(spec, dir, pending, options.jobs, [&](const std::string& index) {
      progress.update(++done, "sample " + index);
    });
  } catch (...) {
    progress.finish();
    forget_fresh_folder();
    throw;
  }
  progress.finish();
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  const std::vector<int> present = scan_samples(dir, false);
  const DatasetSummary summary =
      write_dataset_reports(dir, all_labels(dir, present), dataset, options.formats);
  Json provenance = Json::object();
  if (resumed > 0)
    provenance["resumed"] = {{"samples_already_complete", resumed}, {"earlier_run", earlier_run}};
  write_provenance(dir, provenance);
  draw_summary_figure(dir, options);
  const int images = static_cast<int>(pending.size()) * cameras;
  std::cout << "dataset " << spec.name;
  if (options.shard_count > 1) std::cout << ", shard " << options.shard << "/" << options.shard_count;
  std::cout << ": " << counted(static_cast<long long>(pending.size()), "sample") << " made, "
            << resumed << " already complete; " << present.size() << " of "
            << counted(spec.samples, "sample") << " in " << dir.string() << "\n";
  print_summary(summary, dir, dataset, options);
  if (images == 0) {  // nothing to do: no rate to give
    std::cout << "no images to make: every sample asked for was already complete\n";
    return 0;
  }
  char rate[160];
  std::snprintf(rate, sizeof(rate), " in %.1f s: %.2f images/s with ", seconds,
                seconds > 0 ? images / seconds : 0.0);
  std::cout << counted(images, "image") << rate << counted(options.jobs, "job") << "\n";
  return 0;
}

int run_dataset_merge(const std::vector<std::string>& dirs, const std::string& out_dir,
                      const DatasetOptions& options) {
  if (dirs.empty()) throw UserError("dataset-merge: expected at least one dataset folder");
  check_output_dir(out_dir);
  check_distinct_folders(dirs, "dataset-merge");
  std::optional<Json> dataset;
  std::string first;
  std::map<int, fs::path> source;  // index -> the folder it comes from
  for (const auto& d : dirs) {
    const Json here = read_dataset_file(d);
    if (!dataset) {
      dataset = here, first = d;
    } else if (here.value("spec_identity", "") != dataset->value("spec_identity", "")) {
      throw UserError(d + ": made from another spec than " + first + " (spec identity " +
                      here.value("spec_identity", "?") + " against " +
                      dataset->value("spec_identity", "?") + "); only shards of one spec merge");
    }
    // Shards of one spec made with different counts hold the same samples: the merge is the
    // largest count.
    if (here.at("samples").get<int>() > dataset->at("samples").get<int>())
      (*dataset)["samples"] = here.at("samples");
    for (int i : scan_samples(d, false)) {
      if (const auto seen = source.find(i); seen != source.end()) {
        throw UserError("dataset-merge: " + d + " and " + seen->second.string() +
                        " both hold sample " + std::to_string(i) +
                        " (the same shard twice, or shards of two splits); give each sample's "
                        "shard once");
      }
      source.emplace(i, d);
    }
  }
  const int n = dataset->at("samples").get<int>();
  std::vector<int> missing;
  for (int i = 0; i < n; ++i) {
    if (!source.count(i)) missing.push_back(i);
  }
  if (!missing.empty()) {
    throw UserError("dataset-merge: " + std::to_string(missing.size()) + " of " +
                    std::to_string(n) + " samples are missing from the folders given (the first: " +
                    std::to_string(missing.front()) +
                    "); make or finish the missing shards (a run resumes) and merge again");
  }
  const fs::path out(out_dir);
  prepare_dataset_dir(out, *dataset, options.force, dataset_report_files());
  const std::vector<int> already = scan_samples(out, true);
  for (const auto& [i, from] : source) {
    if (!std::binary_search(already.begin(), already.end(), i)) copy_sample(from, out, i);
  }
  const std::vector<int> present = scan_samples(out, false);
  const DatasetSummary summary =
      write_dataset_reports(out, all_labels(out, present), *dataset, options.formats);
  Json inputs = Json::array();
  for (const auto& d : dirs) inputs.push_back({{"folder", d}, {"provenance", read_provenance(d)}});
  write_provenance(out, {{"inputs", inputs}});
  draw_summary_figure(out, options);
  std::cout << "merged " << counted(static_cast<long long>(dirs.size()), "folder") << ": "
            << counted(static_cast<long long>(present.size()), "sample") << " in " << out.string()
            << "\n";
  print_summary(summary, out, *dataset, options);
  return 0;
}

}  // namespace sm7::app
