// The worker pool when a worker dies: the task it ran is handed to on_death with the task's last
// note and the signal, the other tasks' results arrive, and the replacement goes on with the dead
// worker's share (or runs the task again, when asked); a task that keeps killing its worker stops
// when on_death says so. Each task's result is a text the test computes itself (task * 10).
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <cstdlib>
#include <functional>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "app/infra/errors.hpp"
#include "app/infra/process_pool.hpp"
#include "support_crash.hpp"

namespace sm7::app {
namespace {

struct PoolRun {
  std::map<int, std::string> results;
  std::vector<PoolDeath> deaths;
};

// `task_count` tasks on `jobs` workers; task `dying` notes "before" and then dies with
// `signal_number` as long as crash_while() says so; on_death records the death and answers `after`.
PoolRun run(int task_count, int jobs, int dying, int signal_number, AfterDeath after,
            const std::function<bool(const std::vector<PoolDeath>&)>& crash_while) {
  PoolRun r;
  PoolOptions options;
  options.isolate = true;
  options.on_death = [&](const PoolDeath& d) {
    r.deaths.push_back(d);
    return after;
  };
  run_process_pool(
      task_count, jobs,
      [&](int task, const PoolNote& note) {
        note("before");
        if (task == dying && crash_while(r.deaths)) testing::die_by_signal(signal_number);
        note("after");
        return std::to_string(task * 10);
      },
      [&](int task, const std::string& line) { r.results[task] = line; }, options);
  return r;
}

const auto always = [](const std::vector<PoolDeath>&) { return true; };

TEST(ProcessPool, ADeadWorkerIsReplacedAndItsShareGoesOn) {
  // 6 tasks on 2 workers: worker 0 runs 0, 2, 4; task 2 kills it, its replacement runs 4.
  const PoolRun r = run(6, 2, 2, SIGSEGV, AfterDeath::kSkip, always);
  ASSERT_EQ(r.deaths.size(), 1u);
  EXPECT_EQ(r.deaths[0].task, 2);
  EXPECT_EQ(r.deaths[0].note, "before");  // the last note it left, not "after"
  EXPECT_EQ(r.deaths[0].signal, SIGSEGV);
  EXPECT_EQ(r.deaths[0].deaths, 1);
  EXPECT_EQ(death_text(r.deaths[0]), "signal 11 (SIGSEGV)");
  const std::map<int, std::string> expected{{0, "0"}, {1, "10"}, {3, "30"}, {4, "40"}, {5, "50"}};
  EXPECT_EQ(r.results, expected);
}

TEST(ProcessPool, ARetriedTaskRunsAgainInTheReplacement) {
  // The task dies while no death is recorded: on_death records one before the replacement is
  // forked, so the replacement sees it and the task's second run returns.
  const PoolRun r = run(4, 2, 1, SIGABRT, AfterDeath::kRetry,
                        [](const std::vector<PoolDeath>& deaths) { return deaths.empty(); });
  ASSERT_EQ(r.deaths.size(), 1u);
  EXPECT_EQ(r.deaths[0].task, 1);
  EXPECT_EQ(death_text(r.deaths[0]), "signal 6 (SIGABRT)");
  const std::map<int, std::string> expected{{0, "0"}, {1, "10"}, {2, "20"}, {3, "30"}};
  EXPECT_EQ(r.results, expected);
}

TEST(ProcessPool, IsolatedWithOneJobADeathLeavesTheCallerRunning) {
  const PoolRun r = run(3, 1, 0, SIGSEGV, AfterDeath::kSkip, always);
  ASSERT_EQ(r.deaths.size(), 1u);
  EXPECT_EQ(r.deaths[0].task, 0);
  const std::map<int, std::string> expected{{1, "10"}, {2, "20"}};
  EXPECT_EQ(r.results, expected);
}

TEST(ProcessPool, ATaskThatKeepsKillingItsWorkerFailsWhenOnDeathSaysSo) {
  std::vector<int> seen;
  PoolOptions options;
  options.on_death = [&](const PoolDeath& d) {
    seen.push_back(d.deaths);
    return d.deaths < 3 ? AfterDeath::kRetry : AfterDeath::kFail;
  };
  std::map<int, std::string> results;
  try {
    run_process_pool(
        4, 2,
        [&](int task, const PoolNote&) {
          if (task == 1) testing::die_by_signal(SIGSEGV);
          return std::to_string(task * 10);
        },
        [&](int task, const std::string& line) { results[task] = line; }, options);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), "a worker process died running task 1: signal 11 (SIGSEGV)");
  }
  EXPECT_EQ(seen, (std::vector<int>{1, 2, 3}));
  // Worker 1's share stops at task 1; worker 0's arrives whole.
  const std::map<int, std::string> expected{{0, "0"}, {2, "20"}};
  EXPECT_EQ(results, expected);
}

TEST(ProcessPool, WithoutOnDeathADeathFailsTheRunAfterTheOthersFinish) {
  std::map<int, std::string> results;
  try {
    run_process_pool(
        4, 2,
        [&](int task) {
          if (task == 0) ::_exit(7);
          return std::to_string(task * 10);
        },
        [&](int task, const std::string& line) { results[task] = line; });
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), "a worker process died running task 0: exit status 7");
  }
  const std::map<int, std::string> expected{{1, "10"}, {3, "30"}};
  EXPECT_EQ(results, expected);
}

TEST(ProcessPool, AWorkerEndedBySigtermInterruptsThePool) {
  // SIGTERM is how a scheduler stops work: an interruption, not a task's crash, so on_death is
  // not asked and nothing is retried.
  int asked = 0;
  PoolOptions options;
  options.on_death = [&](const PoolDeath&) {
    ++asked;
    return AfterDeath::kRetry;
  };
  try {
    run_process_pool(
        4, 2,
        [&](int task, const PoolNote&) {
          if (task == 1) ::raise(SIGTERM);
          return std::to_string(task * 10);
        },
        [](int, const std::string&) {}, options);
    FAIL() << "no exception";
  } catch (const Interrupted& e) {
    EXPECT_EQ(e.signal, SIGTERM);
  }
  EXPECT_EQ(asked, 0);
}

TEST(ProcessPool, SigtermToTheParentStopsAnIsolatedWorker) {
  // The worker sends the parent SIGTERM (as a scheduler would) and waits: the parent forwards it,
  // waits for the worker and throws Interrupted, long before the worker's 30 s are up.
  PoolOptions options;
  options.isolate = true;
  options.on_death = [](const PoolDeath&) { return AfterDeath::kRetry; };
  bool arrived = false;
  try {
    run_process_pool(
        1, 1,
        [](int, const PoolNote&) {
          ::kill(::getppid(), SIGTERM);
          ::sleep(30);
          return std::string("late");
        },
        [&](int, const std::string&) { arrived = true; }, options);
    FAIL() << "no exception";
  } catch (const Interrupted& e) {
    EXPECT_EQ(e.signal, SIGTERM);
  }
  EXPECT_FALSE(arrived);
}

TEST(ProcessPool, InTheCallingProcessNotesGoNowhereAndResultsArrive) {
  std::map<int, std::string> results;
  const pid_t caller = ::getpid();
  run_process_pool(
      3, 1,
      [&](int task, const PoolNote& note) {
        note("working");
        EXPECT_EQ(::getpid(), caller);  // jobs 1, not isolated: no fork
        return std::to_string(task * 10);
      },
      [&](int task, const std::string& line) { results[task] = line; }, {});
  const std::map<int, std::string> expected{{0, "0"}, {1, "10"}, {2, "20"}};
  EXPECT_EQ(results, expected);
}

}  // namespace
}  // namespace sm7::app
