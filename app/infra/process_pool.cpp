#include "app/infra/process_pool.hpp"

#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <vector>

#include "app/infra/errors.hpp"
#include "app/infra/signal_guard.hpp"

namespace sm7::app {
namespace {

// Lines are "task\tOK\ttext", "task\tUSER\tmessage" or "task\tFAIL\tmessage".
std::string one_line(std::string s) {
  for (char& c : s) c = c == '\n' ? ' ' : c;
  return s;
}

template <typename Emit>
void run_share(int task_count, int worker, int jobs, const PoolTask& work, Emit emit) {
  for (int i = worker; i < task_count; i += jobs) {
    try {
      emit(std::to_string(i) + "\tOK\t" + one_line(work(i)) + "\n");
    } catch (const UserError& e) {
      emit(std::to_string(i) + "\tUSER\t" + one_line(e.what()) + "\n");
      return;
    } catch (const std::exception& e) {
      emit(std::to_string(i) + "\tFAIL\t" + one_line(e.what()) + "\n");
      return;
    }
  }
}

void write_all(int fd, const std::string& s) {
  const char* p = s.data();
  std::size_t left = s.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) ::_exit(3);
    p += n;
    left -= static_cast<std::size_t>(n);
  }
}

struct Failure {
  int task = INT_MAX;
  bool user = false;
  std::string message;
};

void take_line(const std::string& line, const PoolResult& on_result, Failure& failure) {
  const auto t1 = line.find('\t');
  const auto t2 = line.find('\t', t1 + 1);
  const int task = std::stoi(line.substr(0, t1));
  const std::string kind = line.substr(t1 + 1, t2 - t1 - 1);
  const std::string text = line.substr(t2 + 1);
  if (kind == "OK") {
    on_result(task, text);
  } else if (task < failure.task) {
    failure = {task, kind == "USER", text};
  }
}

void rethrow(const Failure& f) {
  if (f.task == INT_MAX) return;
  if (f.user) throw UserError(f.message);
  throw std::runtime_error(f.message);
}

}  // namespace

void run_process_pool(int task_count, int jobs, const PoolTask& work, const PoolResult& on_result) {
  if (task_count <= 0) return;
  jobs = std::max(1, std::min(jobs, task_count));
  Failure failure;
  if (jobs == 1) {
    run_share(task_count, 0, 1, work, [&](const std::string& line) {
      take_line(line.substr(0, line.size() - 1), on_result, failure);
    });
    rethrow(failure);
    return;
  }

  std::fflush(nullptr);  // nothing buffered may be written twice by the children
  const SignalGuard signals;
  std::vector<pid_t> pids;
  std::vector<int> fds;
  for (int w = 0; w < jobs; ++w) {
    int fd[2];
    if (::pipe(fd) != 0) throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
    const pid_t pid = ::fork();
    if (pid < 0) throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
    if (pid == 0) {
      signals.restore_in_child();
      ::close(fd[0]);
      for (int other : fds) ::close(other);
      run_share(task_count, w, jobs, work,
                [&](const std::string& line) { write_all(fd[1], line); });
      ::close(fd[1]);
      ::_exit(0);
    }
    ::close(fd[1]);
    pids.push_back(pid);
    fds.push_back(fd[0]);
  }

  std::vector<std::string> partial(jobs);
  std::vector<bool> open(jobs, true);
  int open_count = jobs;
  while (open_count > 0) {
    std::vector<pollfd> p;
    std::vector<int> which;
    for (int w = 0; w < jobs; ++w) {
      if (open[w]) p.push_back({fds[w], POLLIN, 0}), which.push_back(w);
    }
    if (!signals.wait_for_input(p)) {
      // Forward, then wait: no worker may outlive the parent or write after it.
      const int signal_number = signals.received();
      for (pid_t pid : pids) ::kill(pid, signal_number);
      for (int w = 0; w < jobs; ++w) {
        if (open[w]) ::close(fds[w]);
      }
      for (pid_t pid : pids) ::waitpid(pid, nullptr, 0);
      throw Interrupted(signal_number);
    }
    for (std::size_t k = 0; k < p.size(); ++k) {
      if (!(p[k].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      const int w = which[k];
      char buffer[65536];
      const ssize_t n = ::read(fds[w], buffer, sizeof(buffer));
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) {
        open[w] = false;
        --open_count;
        ::close(fds[w]);
        continue;
      }
      partial[w].append(buffer, static_cast<std::size_t>(n));
      std::size_t eol;
      while ((eol = partial[w].find('\n')) != std::string::npos) {
        const std::string line = partial[w].substr(0, eol);
        partial[w].erase(0, eol + 1);
        take_line(line, on_result, failure);
      }
    }
  }
  bool crashed = false;
  for (pid_t pid : pids) {
    int status = 0;
    ::waitpid(pid, &status, 0);
    crashed = crashed || !WIFEXITED(status) || WEXITSTATUS(status) != 0;
  }
  rethrow(failure);
  if (crashed) throw std::runtime_error("a worker process died");
}

}  // namespace sm7::app
