#include "app/infra/programs.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "app/infra/errors.hpp"
#include "app/infra/signal_guard.hpp"

extern char** environ;

namespace sm7::app {

ProgramExit run_program(const std::vector<std::string>& argv,
                        const std::vector<std::pair<std::string, std::string>>& given_env,
                        const std::function<void(const std::string&)>& on_report) {
  if (argv.empty()) throw std::invalid_argument("run_program: no program");
  // The progress pipe: its write end kept open in the program under its own number.
  int report[2] = {-1, -1};
  if (on_report && ::pipe2(report, O_CLOEXEC) != 0)
    throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
  std::vector<std::pair<std::string, std::string>> env = given_env;
  if (on_report) env.emplace_back(kReportFdVariable, std::to_string(report[1]));
  // The child's environment: ours, less the variables `env` replaces, then those.
  std::vector<std::string> environment;
  for (char** e = environ; *e != nullptr; ++e) {
    const std::string entry(*e);
    bool replaced = false;
    for (const auto& [name, value] : env) replaced = replaced || entry.rfind(name + "=", 0) == 0;
    if (!replaced) environment.push_back(entry);
  }
  for (const auto& [name, value] : env) environment.push_back(name + "=" + value);
  std::vector<char*> envp, args;
  for (auto& e : environment) envp.push_back(e.data());
  envp.push_back(nullptr);
  std::vector<std::string> argv_copy = argv;
  for (auto& a : argv_copy) args.push_back(a.data());
  args.push_back(nullptr);

  // SIGINT and SIGTERM held while the program runs: passed on to it, and the caller exits only after
  // it has (Interrupted), so no figure script goes on writing into a folder after sm7sim ended. A
  // pipe whose write end only the program holds tells when it ends, with the signals let through.
  std::fflush(nullptr);
  const SignalGuard signals;
  int alive[2];
  if (::pipe2(alive, O_CLOEXEC) != 0)
    throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, STDERR_FILENO, STDOUT_FILENO);
  posix_spawn_file_actions_adddup2(&actions, alive[1], alive[1]);  // the same fd: kept open in it
  if (on_report) posix_spawn_file_actions_adddup2(&actions, report[1], report[1]);
  posix_spawnattr_t attributes;
  posix_spawnattr_init(&attributes);
  sigset_t defaults;
  sigemptyset(&defaults);
  sigaddset(&defaults, SIGINT);
  sigaddset(&defaults, SIGTERM);
  posix_spawnattr_setsigdefault(&attributes, &defaults);
  posix_spawnattr_setsigmask(&attributes, &signals.caller_mask());
  posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETSIGDEF | POSIX_SPAWN_SETSIGMASK);
  pid_t pid = 0;
  // glibc's posix_spawnp reports a program that cannot be executed (ENOENT, EACCES) as its result.
  const int error = ::posix_spawnp(&pid, args[0], &actions, &attributes, args.data(), envp.data());
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attributes);
  ::close(alive[1]);
  if (on_report) ::close(report[1]);
  const auto close_ends = [&] {
    ::close(alive[0]);
    if (on_report) ::close(report[0]);
  };
  if (error != 0) {
    close_ends();
    return {};
  }
  std::vector<pollfd> ends{{alive[0], POLLIN, 0}};
  if (on_report) ends.push_back({report[0], POLLIN, 0});
  std::string pending;  // a report line not yet ended
  while (true) {
    if (!signals.wait_for_input(ends)) {
      const int signal_number = signals.received();
      ::kill(pid, signal_number);
      close_ends();
      while (::waitpid(pid, nullptr, 0) < 0 && errno == EINTR) {
      }
      throw Interrupted(signal_number);
    }
    if (ends.size() > 1 && (ends[1].revents & (POLLIN | POLLHUP | POLLERR))) {
      char buffer[4096];
      const ssize_t n = ::read(report[0], buffer, sizeof buffer);
      if (n > 0) {
        pending.append(buffer, static_cast<std::size_t>(n));
        for (std::size_t end; (end = pending.find('\n')) != std::string::npos;) {
          on_report(pending.substr(0, end));
          pending.erase(0, end + 1);
        }
      } else if (n == 0 || errno != EINTR) {
        ends.pop_back();  // the program closed it
      }
      continue;
    }
    if (ends[0].revents & (POLLIN | POLLHUP | POLLERR)) break;  // its end closed: it has ended
  }
  close_ends();
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) throw std::runtime_error(std::string("waitpid: ") + std::strerror(errno));
  }
  if (WIFSIGNALED(status)) return {true, 128 + WTERMSIG(status)};
  return {true, WEXITSTATUS(status)};
}

}  // namespace sm7::app
