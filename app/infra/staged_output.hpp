#pragma once
// A command's output folder is its own and is committed as a whole. Every file is written into a
// hidden staging folder beside the output folder (.NAME.sm7-staging-PID in its parent) together with
// the marker kOutputMarker naming the command; commit() then replaces the output folder by the
// staging folder in one step (renameat2 RENAME_EXCHANGE, then the old contents are removed). At any
// point a kill may strike, the output folder holds either the previous output or the new one
// entirely, never a mix. Where the file system cannot exchange, the old folder is first renamed to
// .NAME.sm7-old-PID; a command finding the output folder missing and such a folder of a process
// that no longer runs renames it back. Staging and old folders of dead processes are removed by the
// next command writing that folder. A run that fails before commit() leaves nothing behind and
// never touches the previous output. Messages name the file the user asked for, never the staging
// copy.
//
// The one rule of output folders (docs/scenarios.md): a command may always write into its own
// earlier output folder (recognised by the marker); it refuses a folder holding another command's
// output or files it did not write unless --force (then the folder is replaced as a whole); it
// refuses `/` and the home folder itself even with --force. `dataset` and `dataset-merge` keep the
// same rule with dataset.json as their marker (app/dataset/files.hpp); `plot` only adds figures to
// a folder holding figure data.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace sm7::app {

// The file marking a folder as the output of one sm7sim command: {"written_by": "sm7sim",
// "command": NAME}.
inline constexpr const char* kOutputMarker = ".sm7-output.json";

class StagedOutput {
 public:
  // dir: the output folder (its parents are created if missing); command: the command writing it,
  // recorded in the marker.
  StagedOutput(const std::filesystem::path& dir, std::string command);
  ~StagedOutput();
  StagedOutput(const StagedOutput&) = delete;
  StagedOutput& operator=(const StagedOutput&) = delete;

  const std::filesystem::path& dir() const { return dir_; }
  // Where to write `name` now (inside the staging folder); name may contain sub-folders.
  std::filesystem::path stage(const std::string& name);
  void write_text(const std::string& name, const std::string& text);
  void write_bytes(const std::string& name, const std::vector<std::uint8_t>& bytes);
  // Writes the marker and replaces the output folder by the staged one as a whole.
  void commit();

 private:
  std::filesystem::path dir_;     // as the user named it (messages)
  std::filesystem::path target_;  // the folder replaced (absolute, symlinks resolved)
  std::filesystem::path staging_;
  std::string command_;
};

// Refuses, before any work, an output folder that can never be written: `/` or the home folder
// itself, an existing file, a path under a file, or a folder (or nearest existing parent) the user
// may not write. UserError naming the option's value and why.
void check_output_dir(const std::filesystem::path& dir);

// The rule above, before any work, for a command committing its folder with StagedOutput:
// check_output_dir, then refuses_replacing(dir, reads), then finishes or undoes a commit a killed
// process left half done, then refuses a folder that is not empty and not marked as `command`'s own
// unless `force`, and a folder whose parent cannot be written (the folder is replaced in its
// parent). `reads`: every file and folder the command reads (its scenario, spec, dataset, ...).
void claim_output_dir(const std::filesystem::path& dir, const std::string& command, bool force,
                      const std::vector<std::filesystem::path>& reads);

// Refuses (UserError naming -o, even with --force) an output folder that would take with it, when
// replaced as a whole, something the user still needs: a file or folder of `reads` (which the
// folder is, or holds), or the working folder the command runs in (or a folder above it: `-o .`
// would leave the caller's shell in a deleted folder).
void refuse_replacing(const std::filesystem::path& dir,
                      const std::vector<std::filesystem::path>& reads);

// The marker's text for `command` (what commit() writes). A command that fills its folder piece by
// piece so that a killed run resumes (sweep) writes it first, so that claim_output_dir knows the
// folder as its own.
std::string output_marker_text(const std::string& command);

// Writes one file atomically: a temporary file beside it, then rename.
void write_file_atomically(const std::filesystem::path& path, const std::string& text);

// For tests only: the points of StagedOutput::commit() at which a test may stop the process
// (e.g. _exit in a forked child) to check that a kill there leaves the previous or the new output.
enum class CommitPoint {
  kStaged,         // every file and the marker are in the staging folder, nothing renamed
  kOldMovedAside,  // two-rename commit only: the old folder renamed aside, the new not yet in place
  kSwapped,        // the new folder in place, the old one not yet removed
  kOldHalfRemoved,  // part of the old folder removed
};
struct CommitTestHooks {
  void (*at)(CommitPoint) = nullptr;  // called at each point, when set
  bool no_exchange = false;           // behave as on a file system without RENAME_EXCHANGE
};
CommitTestHooks& commit_test_hooks();

}  // namespace sm7::app
