#pragma once
// A sweep folder as `sm7sim status` sees it (app/infra/work_status.hpp), read without changing
// anything: the points stored whole, the point files that are not (damaged), the temporaries of
// runs still writing or killed (a point file's, a staging or old folder of a commit beside the
// folder, a point's frames folder), the shard its run recorded (provenance.json), and whether the
// spec file and base scenario still hold the text sweep.json records.
#include <filesystem>

#include "app/infra/work_status.hpp"

namespace sm7::app {

// UserError naming dir when it is no sweep folder (no sweep.json, or one of another version).
FolderStatus sweep_folder_status(const std::filesystem::path& dir);

}  // namespace sm7::app
