#pragma once
// How far a sharded piece of work is (`sm7sim status`): what one folder of a dataset or a sweep
// holds, read without changing anything (app/dataset/status.hpp, app/sweep/status.hpp fill it), and
// the folders given together judged as a whole: per folder and in all what is done, missing,
// failed or stale, the shards absent, and the commands that would finish the work. Its output and
// exit status: docs/datasets.md ("How far is it").
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "app/infra/json_util.hpp"
#include "app/infra/shard.hpp"

namespace sm7::app {

// One folder as found on disk.
struct FolderStatus {
  std::string folder;         // as the user named it
  std::string kind;           // "dataset" or "sweep"
  std::string units;          // what is split into shards: "samples" or "points"
  std::string name;           // the spec's name
  std::string identity;       // equal for the folders of one spec (and only for them)
  std::string run_command;    // "dataset", "sweep": the command that makes and resumes it
  std::string merge_command;  // "dataset-merge", "sweep-merge"
  std::string spec;           // the spec's path for the commands (as recorded, else its file name)
  bool spec_found = false;    // spec is where the run read it (else the others' is used)
  std::vector<std::string> run_options;  // what the run needs besides spec, -o and --shard
  int total = 0;                         // units of the whole spec
  std::optional<Shard> shard;            // K/N as the run recorded it (provenance.json)
  bool merged = false;                   // made by the merge command
  bool committed = false;                // provenance.json: a run of it finished
  std::vector<int> complete;             // units whose files are complete, ascending
  std::vector<int> failed;               // units whose files are there but damaged or half written
  std::vector<long> running;             // pids of runs writing the folder now (their temporaries)
  int interrupted = 0;                   // temporaries of runs that no longer run (a kill)
  std::string stale;                     // why the folder no longer matches its spec ("": it does)
};

// True when a process with this pid runs (kill(pid, 0); nothing is sent).
bool process_running(long pid);
// The pid at the end of a temporary's name ("…-1234", "….tmp-1234"), or nullopt.
std::optional<long> trailing_pid(const std::string& name);

// A temporary of a run in a folder (".tmp-…-PID", ".NAME.sm7-staging-PID", …), counted into f:
// being written by a running process (f.running), or left by a killed one (f.interrupted).
void count_temporary(FolderStatus& f, const std::string& name);
// True for a non-empty string of decimal digits (a sample's or point's number in a file name).
bool all_digits(const std::string& s);

// The folders judged together; `text` for people, `json` for scripts (fields: docs/datasets.md),
// `exit_code` 0 when the work is done and merged, 3 when work remains.
struct WorkStatus {
  std::string text;
  Json json;
  int exit_code = 3;
};

WorkStatus judge_work(std::vector<FolderStatus> folders);

// The spec a folder's run read, where it is now: the path provenance.json records (its "spec"
// option), relative paths taken from the folder the run worked in (the folder's absolute path less
// the recorded -o value); nullopt when there is no record or the folder has moved since.
std::optional<std::filesystem::path> recorded_spec_path(const std::filesystem::path& dir,
                                                        const Json& provenance);

// What a folder's provenance.json (`provenance`, null before a run of it finished) says of its run,
// into f (whose run_command, merge_command and units are set): merged (f.merge_command) or its
// shard (f.run_command's --shard, else 0/1), and the spec's path for the commands: as the run was
// given it, else `spec_file` (the name the folder's own file records); where the spec is now when
// it is still there (f.spec_found). Returns the recorded options and that path.
struct RunRecord {
  Json options = Json::object();
  std::optional<std::filesystem::path> spec_path;  // the spec file as it is now, if still there
};
RunRecord read_run_record(FolderStatus& f, const std::filesystem::path& dir, const Json& provenance,
                          const std::string& spec_file);

// A path as the printed commands name it: relative to the working folder when below it, else
// absolute.
std::string path_for_commands(const std::filesystem::path& path);

// A word of a command line as a POSIX shell reads it back ('…' where it needs quoting).
std::string shell_word(const std::string& word);

}  // namespace sm7::app
