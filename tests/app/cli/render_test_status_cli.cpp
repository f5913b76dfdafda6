// `sm7sim status` on real shard folders of a small dataset (4 samples, no obstacle) and a small
// sweep (4 points, 2 of them invalid, 1 trial): a shard alone is work remaining with the missing
// shard's and the merge's commands; shards merged are done (exit 0); a damaged sample or point is
// failed, a temporary of a dead process an interrupted write, one of a live process a run in
// progress; a run that did not finish has its shard inferred from its samples; the same folder or
// shard given twice, a folder of another spec, or one whose spec file has changed since, is stale;
// --json gives the same; bad input is exit 2 naming the folder; and the command changes no byte and
// no time stamp of what it reads. The merges refuse a folder given twice and two folders holding
// the same sample or point, naming both; --shard with N larger than the work is refused naming it.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "support_cli.hpp"

namespace sm7::app {
namespace {

using namespace testing;  // run_cli, ScratchDir, read_text
namespace fs = std::filesystem;
using Json = nlohmann::json;

std::string q(const fs::path& p) { return single_quoted(p); }

std::string dataset_spec(int seed) {
  return "name: small\nseed: " + std::to_string(seed) + "\nsamples: 4\nscene: " + SM7_SOURCE_DIR +
         "/scenes/paper/no_obstacle.yaml\n"
         "poses: {mode: joint_limits, theta1_deg: [-20, 60], theta2_deg: [-120, 0], d3_mm: [0, "
         "150]}\n"
         "cameras: {position_jitter_mm: 20, fovy_scale: [0.95, 1.05]}\n";
}

// Every file and folder under dir (itself included): its bytes (files) and its modification time.
std::map<std::string, std::pair<std::string, fs::file_time_type>> snapshot(const fs::path& dir) {
  std::map<std::string, std::pair<std::string, fs::file_time_type>> s;
  s["."] = {"", fs::last_write_time(dir)};
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    const std::string name = fs::relative(e.path(), dir).string();
    s[name] = {e.is_regular_file() ? read_text(e.path()) : std::string(),
               fs::last_write_time(e.path())};
  }
  return s;
}

Json status_json(const std::string& dirs, int expected_exit) {
  const auto r = run_cli("status --json " + dirs);
  EXPECT_EQ(r.exit_code, expected_exit) << r.out << r.err;
  return Json::parse(r.out);
}

// A pid no process has: a child that has exited and been reaped.
long dead_pid() {
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  int status = 0;
  ::waitpid(child, &status, 0);
  return child;
}

class DatasetStatus : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new ScratchDir("status-dataset");
    spec_ = dir_->write("small.yaml", dataset_spec(5));
    for (int k = 0; k < 2; ++k) {
      const auto r =
          run_cli("dataset " + q(spec_) + " --figures none -o " +
                  q(*dir_ / ("s" + std::to_string(k))) + " --shard " + std::to_string(k) + "/2");
      ASSERT_EQ(r.exit_code, 0) << r.err;
    }
  }
  static void TearDownTestSuite() { delete dir_; }
  static fs::path d(const std::string& name) { return *dir_ / name; }

  static ScratchDir* dir_;
  static fs::path spec_;
};
ScratchDir* DatasetStatus::dir_ = nullptr;
fs::path DatasetStatus::spec_;

TEST_F(DatasetStatus, AShardAloneIsWorkRemainingWithTheCommandsThatFinishIt) {
  const auto r = run_cli("status " + q(d("s0")));
  EXPECT_EQ(r.exit_code, 3) << r.out << r.err;
  EXPECT_NE(r.out.find("shard 1/2 missing"), std::string::npos) << r.out;
  // The missing shard's folder is named after the given one (s0 -> s1), the merge follows.
  EXPECT_NE(r.out.find("sm7sim dataset " + spec_.string() + " -o " + d("s1").string() +
                       " --samples 4 --shard 1/2"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("sm7sim dataset-merge " + d("s0").string() + " " + d("s1").string() +
                       " -o " + d("small").string()),
            std::string::npos)
      << r.out;
  const Json j = status_json(q(d("s0")), 3);
  EXPECT_EQ(j["format"], "sm7sim-status-1");
  EXPECT_EQ(j["kind"], "dataset");
  EXPECT_EQ(j["total"], 4);
  EXPECT_EQ(j["shards"], 2);
  EXPECT_EQ(j["missing_shards"], Json::array({1}));
  EXPECT_EQ(j["folders"][0]["state"], "done");
  EXPECT_EQ(j["folders"][0]["shard"], "0/2");
  EXPECT_EQ(j["folders"][0]["owned"], 2);  // samples 0 and 2
  EXPECT_EQ(j["folders"][0]["done"], 2);
  EXPECT_EQ(j["in_all"], Json({{"done", 2}, {"missing", 2}, {"failed", 0}}));
  EXPECT_EQ(j["commands"].size(), 2u);
  EXPECT_EQ(j["complete"], false);
  // The same folder, or the same shard in another folder, given twice: stale, no command.
  fs::copy(d("s0"), d("s0b"), fs::copy_options::recursive);
  for (const std::string& second : {d("s0").string(), d("s0b").string()}) {
    const Json twice = status_json(q(d("s0")) + " " + q(second), 3);
    EXPECT_EQ(twice["folders"][1]["state"], "stale");
    EXPECT_NE(twice["folders"][1]["stale"].get<std::string>().find(
                  second == d("s0").string() ? "the same folder as" : "the same shard 0/2 as"),
              std::string::npos)
        << twice;
    EXPECT_TRUE(twice["folders"][1]["command"].is_null());
    EXPECT_EQ(twice["in_all"]["done"], 2);
  }
  fs::remove_all(d("s0b"));
}

TEST_F(DatasetStatus, ShardsMergedAreDoneAndTheMergesRefuseTheSameShardTwice) {
  auto r = run_cli("status " + q(d("s0")) + " " + q(d("s1")));
  EXPECT_EQ(r.exit_code, 3) << r.out;  // complete shards, not merged
  EXPECT_NE(r.out.find("sm7sim dataset-merge"), std::string::npos) << r.out;
  r = run_cli("dataset-merge " + q(d("s0")) + " " + q(d("s1")) + " --figures none -o " +
              q(d("merged")));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Json j = status_json(q(d("s0")) + " " + q(d("s1")) + " " + q(d("merged")), 0);
  EXPECT_EQ(j["complete"], true);
  EXPECT_EQ(j["merged_folder"], d("merged").string());
  EXPECT_EQ(j["commands"], Json::array());
  EXPECT_EQ(j["folders"][2]["merged"], true);
  EXPECT_EQ(run_cli("status " + q(d("merged"))).exit_code, 0);

  // The same folder twice, and two folders holding the same samples: refused, naming them.
  r = run_cli("dataset-merge " + q(d("s0")) + " " + q(d("s1")) + " " + q(d("s0")) +
              " --figures none -o " + q(d("twice")));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(d("s0").string() + " is given twice"), std::string::npos) << r.err;
  r = run_cli("dataset-merge " + q(d("s0")) + " " + q(d("merged")) + " --figures none -o " +
              q(d("twice")));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(d("merged").string() + " and " + d("s0").string() + " both hold sample 0"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(d("twice")));
  // N larger than the work.
  r = run_cli("dataset " + q(spec_) + " --figures none -o " + q(d("five")) + " --shard 0/5");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--shard 0/5"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("N <= 4"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(d("five")));
}

TEST_F(DatasetStatus, FailedInterruptedRunningAndUnrecordedShardsAndNothingChanged) {
  // A copy of shard 1 as a killed first run left it: no provenance.json, sample 3 gone, sample 1
  // damaged, a temporary sample folder of a dead process.
  const fs::path k = d("k1");
  fs::copy(d("s1"), k, fs::copy_options::recursive);
  fs::remove(k / "provenance.json");
  fs::remove_all(k / "samples/000003");
  { std::ofstream(k / "samples/000001/labels.json", std::ios::app) << " "; }
  fs::create_directories(k / "samples" / (".tmp-000003-" + std::to_string(dead_pid())));
  // And one of shard 0 being written now (this test's own pid, which runs).
  const fs::path s0_copy = d("r0");
  fs::copy(d("s0"), s0_copy, fs::copy_options::recursive);
  fs::create_directories(s0_copy / "samples" / (".tmp-000002-" + std::to_string(::getpid())));

  const auto before = snapshot(dir_->path());
  const Json j = status_json(q(s0_copy) + " " + q(k), 3);
  const auto r = run_cli("status " + q(s0_copy) + " " + q(k));
  EXPECT_EQ(r.exit_code, 3);
  // Read only: every byte and time stamp as it was, the temporaries still there.
  EXPECT_TRUE(snapshot(dir_->path()) == before);

  const Json& running = j["folders"][0];
  EXPECT_EQ(running["state"], "running");
  EXPECT_EQ(running["running_pids"], Json::array({static_cast<long>(::getpid())}));
  const Json& killed = j["folders"][1];
  EXPECT_EQ(killed["state"], "unfinished");
  EXPECT_EQ(killed["committed"], false);
  EXPECT_EQ(killed["shard"], "1/2");  // inferred: its sample 1 is shard 1's of 2
  EXPECT_EQ(killed["shard_inferred"], true);
  EXPECT_EQ(killed["done"], 0);
  EXPECT_EQ(killed["failed"], 1);
  EXPECT_EQ(killed["missing"], 1);
  EXPECT_EQ(killed["interrupted_writes"], 1);
  EXPECT_EQ(killed["command"],
            "sm7sim dataset " + spec_.string() + " -o " + k.string() + " --samples 4 --shard 1/2");
  EXPECT_EQ(j["missing_shards"], Json::array());
  EXPECT_EQ(j["in_all"], Json({{"done", 2}, {"missing", 2}, {"failed", 1}}));
  EXPECT_NE(r.out.find("being written now (pid " + std::to_string(::getpid()) + ")"),
            std::string::npos)
      << r.out;
  fs::remove_all(k);
  fs::remove_all(s0_copy);
}

TEST_F(DatasetStatus, AnotherSpecAndAChangedSpecFileAreStale) {
  const ScratchDir other("status-dataset-other");
  const fs::path spec = other.write("other.yaml", dataset_spec(6));
  auto r = run_cli("dataset " + q(spec) + " --figures none -o " + q(other / "o"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  Json j = status_json(q(other / "o"), 0);  // unsharded and complete
  EXPECT_EQ(j["folders"][0]["shard"], "0/1");
  j = status_json(q(d("s0")) + " " + q(other / "o"), 3);
  EXPECT_EQ(j["folders"][1]["state"], "stale");
  EXPECT_NE(
      j["folders"][1]["stale"].get<std::string>().find("another spec than " + d("s0").string()),
      std::string::npos);
  EXPECT_TRUE(j["folders"][1]["command"].is_null());
  // The spec file changed since the folder was made: stale, made again with --force.
  other.write("other.yaml", dataset_spec(7));
  j = status_json(q(other / "o"), 3);
  EXPECT_EQ(j["folders"][0]["state"], "stale");
  EXPECT_NE(j["folders"][0]["stale"].get<std::string>().find("has changed since"),
            std::string::npos);
  EXPECT_EQ(j["commands"], Json::array({"sm7sim dataset " + spec.string() + " -o " +
                                        (other / "o").string() + " --samples 4 --force"}));
}

TEST_F(DatasetStatus, BadInputIsNamed) {
  auto r = run_cli("status " + q(d("s0")) + " " + q(d("nowhere")));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(d("nowhere").string() + ": no such folder"), std::string::npos) << r.err;
  EXPECT_EQ(r.out, "");
  r = run_cli("status " + q(d("s0") / "samples"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find((d("s0") / "samples").string() + ": not a dataset or sweep folder"),
            std::string::npos)
      << r.err;
}

// The sweep: the small scene of tests/data, 2 x 2 points.
const std::string kScene = read_text(fs::path(SM7_SOURCE_DIR) / "tests/data/small_scene.yaml");
const char* kStudy = R"(scenario: small.yaml
trials: 1
parameters:
  - {key: cameras.count, values: [2, 3]}
  - {key: 'trajectory.approach_mm[2]', values: [142.3, 9999]}
)";

TEST(SweepStatus, ShardsMissingFailedMergedStaleAndTheMergeRefusesAPointTwice) {
  const ScratchDir dir("status-sweep");
  dir.write("small.yaml", kScene);
  const fs::path spec = dir.write("study.yaml", kStudy);
  const std::string s = "sweep " + q(spec) + " --figures none ";
  ASSERT_EQ(run_cli(s + "--shard 0/2 -o " + q(dir / "s0")).exit_code, 0);
  auto r = run_cli("status " + q(dir / "s0"));
  EXPECT_EQ(r.exit_code, 3) << r.out << r.err;
  EXPECT_NE(r.out.find("sm7sim sweep " + spec.string() + " -o " + (dir / "s1").string() +
                       " --trials 1 --shard 1/2"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("sm7sim sweep-merge " + (dir / "s0").string() + " " + (dir / "s1").string() +
                       " -o " + (dir / "study").string()),
            std::string::npos)
      << r.out;
  ASSERT_EQ(run_cli(s + "--shard 1/2 -o " + q(dir / "s1")).exit_code, 0);
  // A damaged point file and a point file's temporary of a dead process.
  fs::copy(dir / "s1", dir / "d1", fs::copy_options::recursive);
  dir.write("d1/points/000001.json", "{\"point\": ");
  dir.write("d1/points/000003.json.tmp-" + std::to_string(dead_pid()), "{");
  const auto before = snapshot(dir.path());
  Json j = status_json(q(dir / "s0") + " " + q(dir / "d1"), 3);
  EXPECT_TRUE(snapshot(dir.path()) == before);
  EXPECT_EQ(j["kind"], "sweep");
  EXPECT_EQ(j["total"], 4);
  EXPECT_EQ(j["folders"][1]["state"], "unfinished");
  EXPECT_EQ(j["folders"][1]["failed"], 1);
  EXPECT_EQ(j["folders"][1]["done"], 1);
  EXPECT_EQ(j["folders"][1]["interrupted_writes"], 1);
  EXPECT_EQ(j["in_all"], Json({{"done", 3}, {"missing", 1}, {"failed", 1}}));

  // sweep-merge: a folder twice, or two holding the same point, refused naming them.
  r = run_cli("sweep-merge " + q(dir / "s0") + " " + q(dir / "s1") + " " + q(dir / "s0") +
              " --figures none -o " + q(dir / "m"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find((dir / "s0").string() + " is given twice"), std::string::npos) << r.err;
  r = run_cli("sweep-merge " + q(dir / "s0") + " " + q(dir / "s1") + " " + q(dir / "d1") +
              " --figures none -o " + q(dir / "m"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(
      r.err.find((dir / "d1").string() + " and " + (dir / "s1").string() + " both hold point 3"),
      std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(dir / "m"));
  r = run_cli(s + "--shard 4/5 -o " + q(dir / "five"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--shard 4/5"), std::string::npos) << r.err;

  ASSERT_EQ(run_cli("sweep-merge " + q(dir / "s0") + " " + q(dir / "s1") + " --figures none -o " +
                    q(dir / "m"))
                .exit_code,
            0);
  j = status_json(q(dir / "s0") + " " + q(dir / "s1") + " " + q(dir / "m"), 0);
  EXPECT_EQ(j["complete"], true);
  EXPECT_EQ(j["merged_folder"], (dir / "m").string());
  // The base scenario changed since: every folder stale, made again, the merge replaced.
  dir.write("small.yaml", std::string(kScene) + "# edited\n");
  j = status_json(q(dir / "s0") + " " + q(dir / "s1") + " " + q(dir / "m"), 3);
  for (const auto& f : j["folders"]) {
    EXPECT_EQ(f["state"], "stale");
    EXPECT_NE(f["stale"].get<std::string>().find("(the base scenario) has changed since"),
              std::string::npos)
        << f;
  }
  EXPECT_EQ(j["commands"].size(), 3u);
  EXPECT_EQ(j["commands"].back(), "sm7sim sweep-merge " + (dir / "s0").string() + " " +
                                      (dir / "s1").string() + " -o " + (dir / "m").string() +
                                      " --force");
}

}  // namespace
}  // namespace sm7::app
