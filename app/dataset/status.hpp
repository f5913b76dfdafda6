#pragma once
// A dataset folder as `sm7sim status` sees it (app/infra/work_status.hpp), read without changing
// anything: the samples complete (their manifest and every file agreeing), damaged or half written,
// the temporary sample folders of runs still writing or killed, the shard its run recorded
// (provenance.json), and whether the spec file it names still gives its spec identity.
#include <filesystem>

#include "app/infra/work_status.hpp"

namespace sm7::app {

// UserError naming dir when it is no dataset folder (no dataset.json).
FolderStatus dataset_folder_status(const std::filesystem::path& dir);

}  // namespace sm7::app
