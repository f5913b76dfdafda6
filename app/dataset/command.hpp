#pragma once
// `sm7sim dataset SPEC.yaml -o DIR [--samples N] [--shard K/N] [--jobs J] [--force] [--figures F]`: labelled
// images of the simulated cell with ground-truth visibility (spec schema and files:
// docs/datasets.md). `sm7sim dataset-merge DIR1 DIR2 ... -o OUT`: shards into one dataset, the same
// files as one unsharded run. Both draw the summary figure from its data once the files are written.
#include <string>
#include <vector>

#include "app/dataset/formats.hpp"
#include "app/report/figures.hpp"

namespace sm7::app {

struct DatasetOptions {
  int shard = 0;        // K of --shard K/N: this run makes the indices K, K + N, K + 2N, ...
  int shard_count = 1;  // N
  int jobs = 1;
  int samples = 0;  // --samples N: overrides the spec's count (0: the spec's)
  bool force = false;
  std::vector<std::string> figure_formats{
      "png"};              // --figures (app/report/figures.hpp); empty: none
  DatasetFormats formats;  // --format
};

// "K/N" with 0 <= K < N; UserError otherwise.
void parse_shard(const std::string& text, DatasetOptions& options);
// --samples N with N in [1, kMaxDatasetSamples]; UserError otherwise.
void parse_samples(int samples, DatasetOptions& options);

int run_dataset(const std::string& spec_path, const std::string& out_dir,
                const DatasetOptions& options);
int run_dataset_merge(const std::vector<std::string>& dirs, const std::string& out_dir,
                      const DatasetOptions& options);

}  // namespace sm7::app
