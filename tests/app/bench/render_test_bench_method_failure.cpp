// bench with a method that throws or segfaults (added at run time, as a plug-in's are): the command
// returns, exit status 1 whatever the baseline, bench.json names the failure in the condition's
// method_failures with nothing placed, and --update-baseline writes no baseline.
#include <gtest/gtest.h>
#include <signal.h>

#include <cstdlib>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "app/bench/suite.hpp"
#include "controller/method_registry.hpp"
#include "support_cli.hpp"
#include "support_crash.hpp"

namespace sm7::bench {
namespace {

using app::testing::read_text;
using app::testing::ScratchDir;

class Failing : public controller::EstimationMethod {
 public:
  explicit Failing(bool crash) : crash_(crash) {}
  controller::MethodEstimate estimate(const controller::MethodInput&,
                                      const controller::EstimationContext&) override {
    if (!crash_) throw std::runtime_error("no estimate today");
    app::testing::die_by_signal(SIGSEGV);
  }

 private:
  bool crash_;
};

controller::MethodSpec failing(const std::string& name, bool crash) {
  controller::MethodSpec spec;
  spec.name = name;
  spec.summary = "fails on purpose";
  spec.make = [crash](const controller::MethodValues&,
                      const std::vector<controller::CameraKnowledge>&) {
    return std::unique_ptr<controller::EstimationMethod>(std::make_unique<Failing>(crash));
  };
  spec.source = "tests/app/bench/render_test_bench_method_failure.cpp";
  return spec;
}

void add_failing_methods() {
  static const bool added = [] {
    controller::add_methods({failing("bench_throws", false), failing("bench_segfaults", true)});
    return true;
  }();
  (void)added;
}

// bench of one condition, one trial, with `method`; its exit status and bench.json.
std::pair<int, nlohmann::json> bench(const ScratchDir& dir, const std::string& method,
                                     bool update_baseline) {
  BenchOptions o;
  o.out_dir = (dir / "out").string();
  o.force = true;
  o.trials = 1;
  o.conditions = {"no_obstacle"};
  o.method = method;
  if (update_baseline) o.baseline = (dir / "baseline.json").string(), o.update_baseline = true;
  const int status = run_bench(o);
  return {status, nlohmann::json::parse(read_text(dir / "out" / "bench.json"))};
}

TEST(BenchMethodFailure, AThrowingMethodFailsTheRunAndWritesNoBaseline) {
  add_failing_methods();
  const ScratchDir dir("bench_throws");
  const auto [status, doc] = bench(dir, "bench_throws", true);
  EXPECT_EQ(status, 1);
  const nlohmann::json& c = doc["conditions"].at(0);
  EXPECT_EQ(c["trials_placed"], 0);
  EXPECT_EQ(c["method_failures"],
            nlohmann::json::array({"method 'bench_throws' threw: no estimate today"}));
  EXPECT_FALSE(std::filesystem::exists(dir / "baseline.json"));
}

TEST(BenchMethodFailure, ACrashingMethodFailsItsConditionNotTheCommand) {
  add_failing_methods();
  const ScratchDir dir("bench_segfaults");
  const auto [status, doc] = bench(dir, "bench_segfaults", false);
  EXPECT_EQ(status, 1);
  const nlohmann::json& c = doc["conditions"].at(0);
  EXPECT_EQ(c["condition"], "no_obstacle");
  EXPECT_EQ(c["trials_placed"], 0);
  EXPECT_TRUE(c["placement_error_rms_mm"]["mean"].is_null());
  EXPECT_TRUE(c["time_ratio"].is_null());
  EXPECT_EQ(c["method_failures"],
            nlohmann::json::array({"method 'bench_segfaults' crashed: signal 11 (SIGSEGV)"}));
}

}  // namespace
}  // namespace sm7::bench
