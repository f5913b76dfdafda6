#include "app/dataset/status.hpp"

#include <algorithm>
#include <cctype>

#include "app/dataset/files.hpp"
#include "app/dataset/formats.hpp"
#include "app/dataset/sha256.hpp"
#include "app/infra/errors.hpp"
#include "app/infra/provenance.hpp"
#include "app/scenario/dataset_spec.hpp"

namespace sm7::app {
namespace fs = std::filesystem;

FolderStatus dataset_folder_status(const fs::path& dir) {
  const Json dataset = read_dataset_file(dir);  // UserError: not a dataset folder
  FolderStatus f;
  f.folder = dir.string();
  f.kind = "dataset";
  f.units = "samples";
  f.run_command = "dataset";
  f.merge_command = "dataset-merge";
  try {
    f.name = dataset.at("name").get<std::string>();
    f.identity = dataset.at("spec_identity").get<std::string>();
    f.total = dataset.at("samples").get<int>();
  } catch (const std::exception&) {
    throw UserError((dir / kDatasetFile).string() +
                    ": not a dataset file of this version (expected name, spec_identity, samples)");
  }
  const Json provenance = read_provenance(dir);
  f.committed = !provenance.is_null();
  const RunRecord run = read_run_record(f, dir, provenance, dataset.value("spec_file", "SPEC"));
  const Json& options = run.options;
  if (run.spec_path) {
    try {
      const std::string now =
          sha256_hex(dataset_spec_identity_text(load_dataset_spec(*run.spec_path)));
      if (now != f.identity)
        f.stale =
            run.spec_path->string() + " has changed since the folder was made (its spec identity)";
    } catch (const UserError& e) {
      f.stale = run.spec_path->string() + " no longer loads (" + e.what() + ")";
    }
  }
  f.run_options = {"--samples", std::to_string(f.total)};
  const Json formats = options.value("--format", Json(nullptr));
  if (formats.is_string() && formats.get<std::string>() != kDefaultDatasetFormats)
    f.run_options.insert(f.run_options.end(), {"--format", formats.get<std::string>()});

  // The folder's files, read only (scan_samples would clear the temporaries).
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind(".tmp-", 0) == 0) count_temporary(f, name);
  }
  for (const auto& e : fs::directory_iterator(dir / kSamplesDir, ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind(".tmp-", 0) == 0) {
      count_temporary(f, name);
    } else if (name.size() == 6 && all_digits(name)) {
      const int index = std::stoi(name);
      if (index >= f.total) continue;  // not this folder's count: no sample of it
      (sample_complete(dir, index) ? f.complete : f.failed).push_back(index);
    }
  }
  std::sort(f.complete.begin(), f.complete.end());
  std::sort(f.failed.begin(), f.failed.end());
  return f;
}

}  // namespace sm7::app
