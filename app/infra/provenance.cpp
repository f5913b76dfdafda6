#include "app/infra/provenance.hpp"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <vector>

#include "app/infra/staged_output.hpp"
#include "app/infra/version.hpp"

namespace sm7::app {
namespace fs = std::filesystem;
namespace {

struct Written {
  fs::path dir;
  std::function<Json()> doc;  // the file's content, from the record as it is then
};

struct Process {
  std::chrono::system_clock::time_point start_utc = std::chrono::system_clock::now();
  std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();
  Json argv = Json::array();
  std::string command;
  Json options = Json::object();
  Json seeds = Json::object();
  Json plugins = Json::array();
  std::string mujoco_version;
  std::string source_commit = "unknown";
  std::function<std::optional<std::string>()> gl_renderer;
  std::optional<Json> gl_renderer_found;  // asked once
  std::vector<Written> written;
};

Process& process() {
  static Process p;
  return p;
}

// "2026-12-21T14:53:48.123Z"
std::string utc_iso8601(std::chrono::system_clock::time_point t) {
  const auto ms =
      std::chrono::duration_cast<std::chrono::milliseconds>(t.time_since_epoch()).count();
  const std::time_t seconds = static_cast<std::time_t>(ms / 1000);
  std::tm tm{};
  ::gmtime_r(&seconds, &tm);
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%04d-%02d-%02dT%02d:%02d:%02d.%03dZ", tm.tm_year + 1900,
                tm.tm_mon + 1, tm.tm_mday, tm.tm_hour, tm.tm_min, tm.tm_sec,
                static_cast<int>(ms % 1000));
  return buf;
}

// The first "model name" of /proc/cpuinfo, or null.
Json cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("model name", 0) != 0) continue;
    const std::size_t colon = line.find(':');
    if (colon == std::string::npos) break;
    const std::size_t begin = line.find_first_not_of(" \t", colon + 1);
    return begin == std::string::npos ? Json(nullptr) : Json(line.substr(begin));
  }
  return nullptr;
}

Json gl_renderer() {
  Process& p = process();
  if (!p.gl_renderer_found) {
    std::optional<std::string> r;
    if (p.gl_renderer) r = p.gl_renderer();
    p.gl_renderer_found = r ? Json(*r) : Json(nullptr);
  }
  return *p.gl_renderer_found;
}

std::string text_of(const Json& doc) {
  return doc.dump(2) + "\n";
}

Json with_extras(Json record, const Json& extras) {
  for (const auto& [key, value] : extras.items()) record[key] = value;
  return record;
}

void remember(const fs::path& dir, std::function<Json()> doc) {
  for (Written& w : process().written) {
    if (w.dir == dir) {
      w.doc = std::move(doc);
      return;
    }
  }
  process().written.push_back({dir, std::move(doc)});
}

}  // namespace

void begin_provenance(int argc, const char* const* argv) {
  Process& p = process();
  p.start_utc = std::chrono::system_clock::now();
  p.start = std::chrono::steady_clock::now();
  p.argv = Json::array();
  for (int i = 0; i < argc; ++i) p.argv.push_back(argv[i]);
}

void set_provenance_command(const std::string& command, Json options) {
  process().command = command;
  process().options = std::move(options);
}

void set_provenance_mujoco_version(const std::string& version) {
  process().mujoco_version = version;
}

void set_provenance_source_commit(const std::string& commit) {
  process().source_commit = commit;
}

void set_provenance_gl_renderer(std::function<std::optional<std::string>()> renderer) {
  process().gl_renderer = std::move(renderer);
  process().gl_renderer_found.reset();
}

void add_provenance_seed(const std::string& what, std::uint64_t seed) {
  process().seeds[what] = seed_json(seed);
}

void add_provenance_plugin(const std::string& path, std::uintmax_t size_bytes,
                           const std::string& content_hash) {
  process().plugins.push_back(
      {{"path", path}, {"size_bytes", size_bytes}, {"content_hash", content_hash}});
}

Json provenance_record() {
  const Process& p = process();
  const auto end_utc = std::chrono::system_clock::now();
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - p.start).count();
  Json r;
  r["format"] = kProvenanceFormat;
  r["command"] = p.command;
  r["program"] = {{"name", "sm7sim"}, {"version", kVersion}, {"source_commit", p.source_commit}};
  r["argv"] = p.argv;
  r["options"] = p.options;
  r["seeds"] = p.seeds;
  r["plugins"] = p.plugins;
  r["start_utc"] = utc_iso8601(p.start_utc);
  r["end_utc"] = utc_iso8601(end_utc);
  r["wall_time_s"] = wall_s;
  const long cpus = ::sysconf(_SC_NPROCESSORS_ONLN);
  r["machine"] = {
      {"cpu_model", cpu_model()},
      {"logical_cpus", cpus > 0 ? Json(cpus) : Json(nullptr)},
      {"gl_renderer", gl_renderer()},
      {"mujoco_version", p.mujoco_version.empty() ? Json(nullptr) : Json(p.mujoco_version)}};
  return r;
}

Json read_provenance(const fs::path& dir) {
  std::ifstream in(dir / kProvenanceFile);
  if (!in) return nullptr;
  Json doc = Json::parse(in, nullptr, false);
  return doc.is_discarded() || !doc.is_object() ? Json(nullptr) : doc;
}

void stage_provenance(StagedOutput& out, const Json& extras) {
  const auto doc = [extras] { return with_extras(provenance_record(), extras); };
  out.write_text(kProvenanceFile, text_of(doc()));
  remember(out.dir(), doc);
}

void write_provenance(const fs::path& dir, const Json& extras) {
  const auto doc = [extras] { return with_extras(provenance_record(), extras); };
  write_file_atomically(dir / kProvenanceFile, text_of(doc()));
  remember(dir, doc);
}

void record_figures_redrawn(const fs::path& dir) {
  const Json before = read_provenance(dir);
  const auto doc = [before] {
    if (before.is_null()) return provenance_record();
    Json d = before;
    if (!d.contains("figures_redrawn") || !d["figures_redrawn"].is_array())
      d["figures_redrawn"] = Json::array();
    d["figures_redrawn"].push_back(provenance_record());
    return d;
  };
  write_file_atomically(dir / kProvenanceFile, text_of(doc()));
  remember(dir, doc);
}

void finish_provenance() {
  for (const Written& w : process().written) {
    std::error_code ec;
    if (!fs::is_directory(w.dir, ec)) continue;
    write_file_atomically(w.dir / kProvenanceFile, text_of(w.doc()));
  }
}

}  // namespace sm7::app
