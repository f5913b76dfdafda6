#pragma once
// What made an output folder: provenance.json beside the results (its fields: docs/scenarios.md,
// "What made a folder"). One record per command run: the program (version, source commit), the
// command line as given, every option's value (defaults included), the seeds, the start and end
// time (UTC, ISO 8601), the wall time and the machine (CPU, GL renderer, MuJoCo version). The file
// is written with the results (inside a StagedOutput before its commit, or atomically beside
// results written in place) and, once the command has ended (figures drawn), written again with its
// end time: so a folder holds it exactly when its results are complete, and a command that fails
// leaves none.
//
// A folder made from other folders keeps their records: a resumed sweep or dataset its earlier
// run's (`earlier_run`), a merge each input's (`inputs`), and `plot` appends its own record to the
// folder's `figures_redrawn`. It is the one file of a folder that differs from run to run (with
// compare's timing.json): comparisons of folders leave it out.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>

#include "app/infra/json_util.hpp"

namespace sm7::app {

class StagedOutput;

inline constexpr const char* kProvenanceFile = "provenance.json";
inline constexpr const char* kProvenanceFormat = "sm7sim-provenance-1";

// The process's record, begun by main before the command line is parsed (the start time, argv).
void begin_provenance(int argc, const char* const* argv);
// The command and every option's value (main, once parsed); the machine's MuJoCo version; how to
// learn the GL renderer the command rendered with (called once, when a record is first written;
// nullopt: it rendered nothing).
void set_provenance_command(const std::string& command, Json options);
void set_provenance_mujoco_version(const std::string& version);
// The program's source commit (app/cli/build_info.hpp); "unknown" until set.
void set_provenance_source_commit(const std::string& commit);
void set_provenance_gl_renderer(std::function<std::optional<std::string>()> renderer);
// A seed the command drew from, under the name of what it seeds ("scenario", "spec", ...).
void add_provenance_seed(const std::string& what, std::uint64_t seed);

// A method plug-in the command loaded (app/plugin/plugin_loader.hpp), in the order loaded: its
// canonical path, size and content hash, so a folder names the code its methods ran.
void add_provenance_plugin(const std::string& path, std::uintmax_t size_bytes,
                           const std::string& content_hash);

// This process's record now: end time and wall time as of this call.
Json provenance_record();

// DIR/provenance.json as a command wrote it, or null (none, or not readable as JSON).
Json read_provenance(const std::filesystem::path& dir);

// Writes the record (with `extras`: earlier_run, inputs, ...) into the folder `out` commits; once
// the command ends, finish_provenance writes it again there with its end time.
void stage_provenance(StagedOutput& out, const Json& extras = Json::object());
// The same for a folder written in place (dataset): DIR/provenance.json written atomically.
void write_provenance(const std::filesystem::path& dir, const Json& extras = Json::object());
// plot: appends this record to DIR/provenance.json's figures_redrawn (a folder without the file,
// written before provenance was recorded, gets plot's own record).
void record_figures_redrawn(const std::filesystem::path& dir);
// Writes each file above once more with the command's end time (main, once the command returned).
void finish_provenance();

}  // namespace sm7::app
