// provenance.json: every command that writes an output folder writes it beside the results, with
// every field (the program's version and source commit, argv as given, every option's value with
// the defaults, the seeds, UTC start and end, the wall time, the machine); its times are ordered
// and agree with the wall time; resumes and merges keep their inputs' records and plot appends
// its own; a command that fails leaves none. And the time `paper` reports covers its figures: it
// is at least the span from its figure data's files to its last figure, read from the files'
// timestamps.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>
#include <sys/stat.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <regex>

#include "app/infra/version.hpp"
#include "support_cli.hpp"

namespace sm7::app {
namespace {

using namespace testing;  // run_cli, ScratchDir, read_text, kPaperScene
namespace fs = std::filesystem;
using Json = nlohmann::json;

const std::string kMinimal = std::string(SM7_SOURCE_DIR) + "/scenes/examples/minimal.yaml";

// The UTC times and file times come from the system clock, the wall times from the steady clock.
// The two need not agree: a virtual machine's system clock may run fast or slow, or be stepped
// by time synchronisation. How far they moved apart since this test began (each test is its own
// process), read by the test itself, is the slack allowed where a check compares the two.
const auto kSystemAtStart = std::chrono::system_clock::now();
const auto kSteadyAtStart = std::chrono::steady_clock::now();
double clocks_apart_s() {
  const std::chrono::duration<double> system = std::chrono::system_clock::now() - kSystemAtStart;
  const std::chrono::duration<double> steady = std::chrono::steady_clock::now() - kSteadyAtStart;
  return std::abs(system.count() - steady.count());
}

std::string q(const fs::path& p) {
  std::string s(1, '\'');
  s.append(p.string()).push_back('\'');
  return s;
}

// Seconds since the epoch of "YYYY-MM-DDThh:mm:ss.mmmZ" (UTC), or NaN when not of that form.
double utc_seconds(const std::string& text) {
  static const std::regex form(R"((\d{4})-(\d\d)-(\d\d)T(\d\d):(\d\d):(\d\d)\.(\d{3})Z)");
  std::smatch m;
  if (!std::regex_match(text, m, form)) return std::nan("");
  std::tm tm{};
  tm.tm_year = std::stoi(m[1]) - 1900, tm.tm_mon = std::stoi(m[2]) - 1,
  tm.tm_mday = std::stoi(m[3]);
  tm.tm_hour = std::stoi(m[4]), tm.tm_min = std::stoi(m[5]), tm.tm_sec = std::stoi(m[6]);
  return static_cast<double>(::timegm(&tm)) + std::stoi(m[7]) / 1000.0;
}

// The file's modification time, seconds since the epoch.
double mtime_s(const fs::path& p) {
  struct stat st {};
  if (::stat(p.c_str(), &st) != 0) return std::nan("");
  return static_cast<double>(st.st_mtim.tv_sec) + static_cast<double>(st.st_mtim.tv_nsec) * 1e-9;
}

// The source commit the program's build recorded (cmake/build_info.cmake writes it into
// build/generated/app/cli/build_info.cpp), read here from that file, not from the program.
std::string built_commit() {
  const std::string text =
      read_text(fs::path(SM7_CLI).parent_path() / "generated/app/cli/build_info.cpp");
  const std::size_t from = text.find("return \"");
  if (from == std::string::npos) return "";
  const std::size_t begin = from + 8;
  return text.substr(begin, text.find('"', begin) - begin);
}

// True when git knows `sha` as a commit of the source tree.
bool git_has_commit(const std::string& sha) {
  return run_program("git", "-C " + q(SM7_SOURCE_DIR) + " cat-file -e " + sha + "^{commit}")
             .exit_code == 0;
}

// DIR/provenance.json of `command`, with every field of its kind; returns it.
Json expect_provenance(const fs::path& dir, const std::string& command) {
  const fs::path file = dir / "provenance.json";
  EXPECT_TRUE(fs::is_regular_file(file)) << file;
  if (!fs::is_regular_file(file)) return Json();
  const Json p = Json::parse(read_text(file), nullptr, false);
  EXPECT_FALSE(p.is_discarded()) << file << " is not JSON";
  if (p.is_discarded()) return Json();
  EXPECT_EQ(p.value("format", ""), "sm7sim-provenance-1");
  EXPECT_EQ(p.value("command", ""), command);
  EXPECT_EQ(p.at("program").at("name"), "sm7sim");
  EXPECT_EQ(p.at("program").at("version"), kVersion);
  // The commit the build was made from: a commit git knows, "-modified" when tracked files
  // differed, or "unknown" outside git; whatever was committed since the build.
  const std::string commit = p.at("program").at("source_commit").get<std::string>();
  EXPECT_EQ(commit, built_commit());
  if (commit != "unknown") {
    const std::string sha = commit.substr(0, 40);
    EXPECT_TRUE(commit.size() == 40 || commit.substr(40) == "-modified") << commit;
    EXPECT_EQ(sha.find_first_not_of("0123456789abcdef"), std::string::npos) << commit;
    EXPECT_TRUE(git_has_commit(sha)) << commit;
  }
  // argv as given: the program, then the command first among the arguments.
  EXPECT_TRUE(p.at("argv").is_array());
  EXPECT_EQ(p.at("argv").at(1), command);
  EXPECT_TRUE(p.at("options").is_object());
  EXPECT_TRUE(p.at("options").contains("--gl"));  // the top level's option, not given: null
  EXPECT_TRUE(p.at("seeds").is_object());
  const double start = utc_seconds(p.at("start_utc").get<std::string>());
  const double end = utc_seconds(p.at("end_utc").get<std::string>());
  EXPECT_FALSE(std::isnan(start) || std::isnan(end)) << p.at("start_utc") << " " << p.at("end_utc");
  EXPECT_LE(start, end);
  // The wall time is end - start: both times are rounded to milliseconds, and the wall time comes
  // from the steady clock (the two clocks' disagreement over the test is allowed for).
  EXPECT_NEAR(p.at("wall_time_s").get<double>(), end - start, 0.01 + clocks_apart_s());
  // The file was written at the end: not before the end time (the file system's clock, a
  // millisecond's rounding and 10 ms of timestamp granularity allowed).
  EXPECT_GE(mtime_s(file) + 0.02, end);
  const Json& m = p.at("machine");
  EXPECT_TRUE(m.at("cpu_model").is_string() || m.at("cpu_model").is_null());
  EXPECT_GE(m.at("logical_cpus").get<int>(), 1);
  EXPECT_TRUE(m.contains("gl_renderer"));
  const int v = mj_version();
  EXPECT_EQ(m.at("mujoco_version"), std::to_string(v / 100) + "." + std::to_string(v / 10 % 10) +
                                        "." + std::to_string(v % 10));
  return p;
}

bool names_a_renderer(const Json& p) {
  const Json& r = p.at("machine").at("gl_renderer");
  return r.is_string() && !r.get<std::string>().empty();
}

TEST(ProvenanceCli, EveryCommandsFolderSaysWhatMadeIt) {
  const ScratchDir dir("provenance");
  // run: options given as typed, the others at their defaults (flags false, --seed unset: null).
  auto r = run_cli("run " + q(kMinimal) + " --trials 1 --figures none -o " + q(dir / "run"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  Json p = expect_provenance(dir / "run", "run");
  EXPECT_EQ(p.at("argv").size(), 9u);  // the program and 8 arguments
  EXPECT_EQ(p.at("argv").at(2), kMinimal);
  EXPECT_EQ(p.at("options").at("--trials"), "1");
  EXPECT_EQ(p.at("options").at("--figures"), "none");
  EXPECT_EQ(p.at("options").at("--jobs"), "1");  // not given: its default
  EXPECT_EQ(p.at("options").at("--force"), false);
  EXPECT_EQ(p.at("options").at("--full-frames"), false);
  EXPECT_TRUE(p.at("options").at("--seed").is_null());
  EXPECT_EQ(p.at("options").at("scenario"), kMinimal);
  const Json result = Json::parse(read_text(dir / "run/result.json"));
  EXPECT_EQ(p.at("seeds").at("scenario"), result.at("seed"));
  EXPECT_TRUE(names_a_renderer(p));

  r = run_cli("render " + q(kMinimal) + " -o " + q(dir / "render"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(names_a_renderer(expect_provenance(dir / "render", "render")));
  EXPECT_EQ(expect_provenance(dir / "render", "render").at("options").at("--step"), "0");

  r = run_cli("compare " + q(kMinimal) + " --methods paper --figures none -o " + q(dir / "cmp"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(expect_provenance(dir / "cmp", "compare").at("options").at("--methods"), "paper");

  // dataset, in two shards (the second with two workers: the renderer learned from a child), their
  // merge (each shard's record kept), its evaluation (the dataset's record kept).
  const std::string spec = std::string(SM7_SOURCE_DIR) + "/scenes/datasets/occlusion.yaml";
  for (const char* shard : {"0/2", "1/2"}) {
    const fs::path out = dir / (std::string("ds") + shard[0]);
    r = run_cli("dataset " + q(spec) + " --samples 2 --shard " + shard +
                " --figures none --jobs 2 -o " + q(out));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    p = expect_provenance(out, "dataset");
    EXPECT_TRUE(names_a_renderer(p));
    EXPECT_TRUE(p.at("seeds").contains("spec"));
  }
  r = run_cli("dataset-merge " + q(dir / "ds0") + " " + q(dir / "ds1") + " --figures none -o " +
              q(dir / "ds"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  p = expect_provenance(dir / "ds", "dataset-merge");
  ASSERT_EQ(p.at("inputs").size(), 2u);
  EXPECT_EQ(p.at("inputs").at(1).at("provenance"),
            Json::parse(read_text(dir / "ds1/provenance.json")));
  EXPECT_TRUE(p.at("machine").at("gl_renderer").is_null());  // a merge renders nothing
  r = run_cli("dataset-eval " + q(dir / "ds") + " -o " + q(dir / "eval"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(expect_provenance(dir / "eval", "dataset-eval").at("inputs").at(0).at("provenance"),
            Json::parse(read_text(dir / "ds/provenance.json")));

  // sweep: a run cut short by a shard, resumed by the whole (which records the resume and the
  // earlier record), and shards merged.
  const fs::path study = dir.write("study.yaml", "scenario: " + kMinimal +
                                                     "\ntrials: 1\nparameters:\n"
                                                     "  - {key: 'trajectory.approach_mm[2]', "
                                                     "values: [135, 140]}\n");
  r = run_cli("sweep " + q(study) + " --shard 0/2 --figures none -o " + q(dir / "sw0"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Json shard0 = expect_provenance(dir / "sw0", "sweep");
  EXPECT_FALSE(shard0.contains("resumed"));
  r = run_cli("sweep " + q(study) + " --shard 1/2 --figures none -o " + q(dir / "sw1"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = run_cli("sweep-merge " + q(dir / "sw0") + " " + q(dir / "sw1") + " --figures none -o " +
              q(dir / "sw"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(expect_provenance(dir / "sw", "sweep-merge").at("inputs").at(0).at("provenance"),
            shard0);
  r = run_cli("sweep " + q(study) + " --figures none -o " + q(dir / "sw0"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  p = expect_provenance(dir / "sw0", "sweep");
  EXPECT_EQ(p.at("resumed").at("points_already_complete"), 1);
  EXPECT_EQ(p.at("resumed").at("earlier_run"), shard0);

  // plot: its record appended to the folder's, which is kept.
  const Json before = Json::parse(read_text(dir / "run/provenance.json"));
  r = run_cli("plot " + q(dir / "run"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  p = expect_provenance(dir / "run", "run");
  Json kept = p;
  kept.erase("figures_redrawn");
  EXPECT_EQ(kept, before);
  ASSERT_EQ(p.at("figures_redrawn").size(), 1u);
  EXPECT_EQ(p.at("figures_redrawn").at(0).at("command"), "plot");
  EXPECT_EQ(p.at("figures_redrawn").at(0).at("options").at("--figures"), "png");
}

TEST(ProvenanceCli, AFailedCommandLeavesNone) {
  const ScratchDir dir("provenance-fail");
  // Bad input in the scenario, in an option, and an input folder that does not exist: exit 2.
  const fs::path bad = dir.write("bad.yaml", read_text(kMinimal) + "unknown_key: 1\n");
  for (const std::string& args : {"run " + q(bad) + " -o " + q(dir / "a"),
                                  "run " + q(kMinimal) + " --figures gif -o " + q(dir / "b"),
                                  "dataset-eval " + q(dir / "missing") + " -o " + q(dir / "c")}) {
    const auto r = run_cli(args);
    EXPECT_EQ(r.exit_code, 2) << args << ": " << r.err;
  }
  for (const char* out : {"a", "b", "c"}) EXPECT_FALSE(fs::exists(dir / out)) << out;
}

// The time paper prints (and its provenance's wall time) includes the figures it draws: at least
// the span from its first figure data file to its last figure, from the files' timestamps.
TEST(ProvenanceCli, PaperReportsTheTimeOfItsFiguresToo) {
  const ScratchDir dir("provenance-paper");
  const fs::path out = dir / "paper";
  const auto r = run_cli("paper --trials 1 --jobs 2 -o " + q(out));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(r.out, m, std::regex(R"(trials? in ([0-9.]+) s)"))) << r.out;
  const double printed_s = std::stod(m[1]);
  double first_data = 1e300, last_figure = 0.0;
  int figures = 0;
  for (const auto& e : fs::recursive_directory_iterator(out)) {
    const std::string name = e.path().filename().string();
    if (name.size() > 9 && name.substr(name.size() - 9) == "_data.csv")
      first_data = std::min(first_data, mtime_s(e.path()));
    if (e.path().extension() == ".png")
      last_figure = std::max(last_figure, mtime_s(e.path())), ++figures;
  }
  ASSERT_EQ(figures, 17);  // 15 conditions' tracks, Figs 8 and 9
  const double drawing_s = last_figure - first_data;
  ASSERT_GT(drawing_s, 0.0);
  // Printed with one decimal: 0.05 s of rounding; drawing_s is of the system clock, the printed
  // and wall times of the steady clock.
  EXPECT_GE(printed_s + 0.05 + clocks_apart_s(), drawing_s) << r.out;
  const Json p = expect_provenance(out, "paper");
  EXPECT_GE(p.at("wall_time_s").get<double>() + clocks_apart_s(), drawing_s);
  EXPECT_GE(p.at("wall_time_s").get<double>() + 0.05, printed_s);
  EXPECT_GE(utc_seconds(p.at("end_utc").get<std::string>()) + 0.02, last_figure);
  EXPECT_EQ(p.at("options").at("--trials"), "1");
  EXPECT_TRUE(names_a_renderer(p));  // two workers rendered; the renderer learned from a child
  // The same folder's summary.csv names each statistic as compare.csv does (docs/names.md).
  const std::string csv = read_text(out / "summary.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "condition,region,type,trials_placed,placement_error_rms_mean_mm,"
            "placement_error_rms_std_mm,placement_error_rms_min_mm,placement_error_rms_max_mm,"
            "placement_error_euclid_mean_mm,fit_rms_min_px,fit_rms_max_px,"
            "paper_placement_error_rms_mm,paper_fit_error_px");
}

}  // namespace
}  // namespace sm7::app
