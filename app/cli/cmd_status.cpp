#include "app/cli/cmd_status.hpp"

#include <filesystem>
#include <iostream>

#include "app/dataset/files.hpp"
#include "app/dataset/status.hpp"
#include "app/infra/errors.hpp"
#include "app/infra/work_status.hpp"
#include "app/sweep/command.hpp"
#include "app/sweep/status.hpp"

namespace sm7::app {
namespace fs = std::filesystem;

int run_status(const std::vector<std::string>& dirs, bool json) {
  if (dirs.empty()) throw UserError("status: expected at least one dataset or sweep folder");
  std::vector<FolderStatus> folders;
  for (const auto& d : dirs) {
    std::error_code ec;
    if (!fs::exists(d, ec)) throw UserError(d + ": no such folder");
    if (!fs::is_directory(d, ec)) throw UserError(d + ": not a folder");
    if (fs::is_regular_file(fs::path(d) / kDatasetFile, ec)) {
      folders.push_back(dataset_folder_status(d));
    } else if (fs::is_regular_file(fs::path(d) / kSweepFile, ec)) {
      folders.push_back(sweep_folder_status(d));
    } else {
      throw UserError(d + ": not a dataset or sweep folder (expected " + kDatasetFile + " or " +
                      kSweepFile + " in it)");
    }
  }
  const WorkStatus status = judge_work(std::move(folders));
  if (json) {
    std::cout << status.json.dump(2) << "\n";
  } else {
    std::cout << status.text;
  }
  return status.exit_code;
}

}  // namespace sm7::app
