// A method that throws or crashes fails its own trial, never the run or the other methods' results.
// Methods added at run time (controller::add_methods, as a plug-in's are) throw from estimate, throw
// something that is not a std::exception from their factory, raise SIGSEGV in estimate, or abort()
// in calibration_moves. Through run_method_tasks and run_trial_tasks with jobs 1 (a worker: the
// methods are not built in) and 2: the calls return, each failing method's trials carry
// method_failed and the message naming it and the exception's message or the signal, and every
// other method's results are bit for bit (their wire lines, app/rig/trial_wire.hpp, the method's
// wall time, a timing, left out) those of a run without the failing ones, made in the calling
// process. Every run here forks before any renders in this process; the run in the calling process
// comes last.
#include <gtest/gtest.h>
#include <signal.h>

#include <cstdlib>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "app/rig/trial_pool.hpp"
#include "app/rig/trial_wire.hpp"
#include "app/scenario/scenario.hpp"
#include "controller/method_registry.hpp"
#include "support_crash.hpp"

namespace sm7::app {
namespace {

// The paper's method with one call of it failing: estimate throws or raises SIGSEGV, or
// calibration_moves aborts.
enum class Failure { kThrow, kSegv, kAbort };
class FailingMethod : public controller::EstimationMethod {
 public:
  FailingMethod(Failure failure, const std::vector<controller::CameraKnowledge>& cameras)
      : failure_(failure),
        paper_(controller::make_method(controller::MethodChoice{"paper", {}}, cameras)) {}
  std::vector<controller::JointSet> calibration_moves(
      const std::vector<controller::JointSet>& plan,
      const controller::EstimationContext& context) override {
    if (failure_ == Failure::kAbort) std::abort();
    return paper_->calibration_moves(plan, context);
  }
  controller::MethodEstimate estimate(const controller::MethodInput& input,
                                      const controller::EstimationContext& context) override {
    if (failure_ == Failure::kThrow) throw std::runtime_error("no fit from these samples");
    if (failure_ == Failure::kSegv) testing::die_by_signal(SIGSEGV);
    return paper_->estimate(input, context);
  }

 private:
  Failure failure_;
  std::unique_ptr<controller::EstimationMethod> paper_;
};

controller::MethodSpec failing(const std::string& name, Failure failure) {
  controller::MethodSpec spec;
  spec.name = name;
  spec.summary = "fails on purpose";
  spec.make = [failure](const controller::MethodValues&,
                        const std::vector<controller::CameraKnowledge>& cameras) {
    return std::unique_ptr<controller::EstimationMethod>(
        std::make_unique<FailingMethod>(failure, cameras));
  };
  spec.source = "tests/app/rig/render_test_method_failure.cpp";
  return spec;
}

void add_failing_methods() {
  static const bool added = [] {
    std::vector<controller::MethodSpec> specs = {
        failing("throws", Failure::kThrow), failing("segfaults", Failure::kSegv),
        failing("aborts", Failure::kAbort), failing("odd_factory", Failure::kThrow)};
    specs.back().make = [](const controller::MethodValues&,
                           const std::vector<controller::CameraKnowledge>&)
        -> std::unique_ptr<controller::EstimationMethod> { throw 42; };
    controller::add_methods(std::move(specs));
    return true;
  }();
  (void)added;
}

controller::MethodChoice choice(const std::string& name) {
  return {name, {}};
}

Scenario small_scene() {
  return load_scenario(std::string(SM7_SOURCE_DIR) + "/tests/data/small_scene.yaml");
}

// A result's wire line without its wall time.
std::string exact(TrialResult r) {
  r.method_wall_s = 0.0;
  return to_wire(r);
}

std::vector<TrialTask> trials(int scenarios, int n) {
  std::vector<TrialTask> tasks;
  for (int s = 0; s < scenarios; ++s)
    for (int t = 0; t < n; ++t) tasks.push_back({s, t});
  return tasks;
}

TEST(MethodFailure, CompareKeepsTheOtherMethodsResultsAndNamesTheFailure) {
  add_failing_methods();
  const std::vector<Scenario> scenarios = {small_scene()};
  const std::vector<TrialTask> tasks = trials(1, 2);
  const std::vector<controller::MethodChoice> with = {choice("paper"),  choice("throws"),
                                                      choice("refine"), choice("segfaults"),
                                                      choice("aborts"), choice("odd_factory")};
  const std::vector<std::string> failed_message = {
      "",
      "method 'throws' threw: no fit from these samples",
      "",
      "method 'segfaults' crashed: signal 11 (SIGSEGV)",
      "method 'aborts' crashed: signal 6 (SIGABRT)",
      "method 'odd_factory' threw: an exception that is not a std::exception"};
  const auto one = run_method_tasks(scenarios, tasks, with, 1);
  const auto two = run_method_tasks(scenarios, tasks, with, 2);
  // Built-in methods alone with jobs 1: in the calling process.
  const auto without = run_method_tasks(scenarios, tasks, {choice("paper"), choice("refine")}, 1);
  ASSERT_EQ(one.size(), tasks.size());
  ASSERT_EQ(two.size(), tasks.size());
  for (std::size_t i = 0; i < tasks.size(); ++i) {
    ASSERT_EQ(one[i].size(), with.size());
    ASSERT_EQ(two[i].size(), with.size());
    std::size_t kept = 0;
    for (std::size_t m = 0; m < with.size(); ++m) {
      SCOPED_TRACE(with[m].name + " trial " + std::to_string(i));
      EXPECT_EQ(exact(one[i][m]), exact(two[i][m]));  // the same for every jobs
      EXPECT_EQ(one[i][m].method, with[m].name);
      if (failed_message[m].empty()) {
        EXPECT_EQ(exact(one[i][m]), exact(without[i].at(kept++)));
        EXPECT_EQ(one[i][m].status, controller::LoopStatus::kPlaced);
      } else {
        EXPECT_EQ(one[i][m].status, controller::LoopStatus::kMethodFailed);
        EXPECT_EQ(one[i][m].message, failed_message[m]);
        EXPECT_EQ(one[i][m].trial, tasks[i].trial);
        EXPECT_FALSE(one[i][m].placement);
      }
    }
  }
}

TEST(MethodFailure, RunFailsTheCrashingScenariosTrialsAlone) {
  add_failing_methods();
  Scenario paper = small_scene();
  Scenario crashing = paper;
  crashing.method = choice("segfaults");
  Scenario throwing = paper;
  throwing.method = choice("throws");
  const std::vector<TrialTask> tasks = trials(3, 2);
  const auto one = run_trial_tasks({paper, crashing, throwing}, tasks, 1);
  const auto two = run_trial_tasks({paper, crashing, throwing}, tasks, 2);
  const auto alone = run_trial_tasks({paper}, trials(1, 2), 1);  // in the calling process
  ASSERT_EQ(one.size(), tasks.size());
  ASSERT_EQ(two.size(), tasks.size());
  for (std::size_t i = 0; i < tasks.size(); ++i) {
    SCOPED_TRACE("task " + std::to_string(i));
    EXPECT_EQ(exact(one[i]), exact(two[i]));
    EXPECT_EQ(one[i].trial, tasks[i].trial);
    if (tasks[i].scenario == 0) {
      EXPECT_EQ(exact(one[i]), exact(alone.at(static_cast<std::size_t>(tasks[i].trial))));
    } else {
      EXPECT_EQ(one[i].status, controller::LoopStatus::kMethodFailed);
      EXPECT_EQ(one[i].message, tasks[i].scenario == 1
                                    ? "method 'segfaults' crashed: signal 11 (SIGSEGV)"
                                    : "method 'throws' threw: no fit from these samples");
    }
  }
}

}  // namespace
}  // namespace sm7::app
