// `dataset` and `dataset-merge`.
#include <memory>
#include <string>
#include <vector>

#include "app/cli/cli.hpp"
#include "app/dataset/command.hpp"
#include "app/dataset/evaluate.hpp"
#include "app/dataset/formats.hpp"
#include "app/report/figures.hpp"

namespace sm7::app {
namespace {

struct DatasetArgs {
  std::string spec, out_dir, shard, figures = kDefaultFigures, formats = kDefaultDatasetFormats;
  int samples = 0;
  DatasetOptions options;
  std::vector<std::string> inputs;
};

void add_format_option(CLI::App* command, std::string& formats) {
  command
      ->add_option("--format", formats,
                   "Dataset files to write: a comma-separated list of native (labels.csv), bop "
                   "(bop/) and coco (annotations.json); samples/ and the summary always")
      ->default_val(kDefaultDatasetFormats);
}

}  // namespace

void add_dataset_commands(CLI::App& cli, Action& action) {
  auto a = std::make_shared<DatasetArgs>();
  auto* ds = cli.add_subcommand(
      "dataset",
      "Labelled images with ground-truth tag visibility, drawn from a dataset spec "
      "(docs/datasets.md); resumes an interrupted run");
  ds->add_option("spec", a->spec, "Dataset spec YAML file")->required();
  ds->add_option("-o,--out", a->out_dir, "Output folder")->required();
  auto* samples = ds->add_option(
      "--samples", a->samples,
      "Make N samples instead of the spec's count (the same samples: a preview, or a dataset grown)");
  ds->add_option("--shard", a->shard,
                 "K/N: make shard K of N (the samples K, K+N, ...); merge with dataset-merge");
  ds->add_option("--jobs", a->options.jobs, "Worker processes on this machine")
      ->default_val(1)
      ->check(CLI::Range(1, 256));
  ds->add_flag("--force", a->options.force,
               "Write into a folder that holds something else (its dataset files are replaced)");
  add_figures_option(ds, a->figures);
  add_format_option(ds, a->formats);
  ds->callback([a, samples, &action] {
    const bool samples_given = samples->count() > 0;
    action = [a, samples_given] {
      if (!a->shard.empty()) parse_shard(a->shard, a->options);
      if (samples_given) parse_samples(a->samples, a->options);
      a->options.figure_formats = parse_figure_formats(a->figures);
      a->options.formats = parse_dataset_formats(a->formats);
      return run_dataset(a->spec, a->out_dir, a->options);
    };
  });

  auto m = std::make_shared<DatasetArgs>();
  auto* merge = cli.add_subcommand(
      "dataset-merge", "Merge dataset shards into one dataset (identical to one unsharded run)");
  merge->add_option("dirs", m->inputs, "Shard folders")->required();
  merge->add_option("-o,--out", m->out_dir, "Output folder")->required();
  merge->add_flag("--force", m->options.force, "Write into a folder that holds something else");
  add_figures_option(merge, m->figures);
  add_format_option(merge, m->formats);
  merge->callback([m, &action] {
    action = [m] {
      m->options.figure_formats = parse_figure_formats(m->figures);
      m->options.formats = parse_dataset_formats(m->formats);
      return run_dataset_merge(m->inputs, m->out_dir, m->options);
    };
  });

  auto e = std::make_shared<EvalOptions>();
  auto dir = std::make_shared<std::string>();
  auto* eval = cli.add_subcommand(
      "dataset-eval",
      "Score detections against a dataset's labels: detection rate, centre and corner error by "
      "visible fraction, COCO keypoint AP (docs/datasets.md)");
  eval->add_option("dir", *dir, "Dataset folder")->required();
  eval->add_option("--detections", e->detections,
                   "COCO keypoint results JSON (default: run the built-in detector on the images)");
  eval->add_option("-o,--out", e->out_dir, "Write evaluation.json and evaluation.csv here");
  add_force_option(eval, e->force);
  eval->callback([e, dir, &action] { action = [e, dir] { return run_dataset_eval(*dir, *e); }; });
}

}  // namespace sm7::app
