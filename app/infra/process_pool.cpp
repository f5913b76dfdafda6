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
#include <map>
#include <stdexcept>
#include <vector>

#include "app/infra/errors.hpp"
#include "app/infra/signal_guard.hpp"

namespace sm7::app {
namespace {

// Lines are "task\tOK\ttext", "task\tUSER\tmessage", "task\tFAIL\tmessage" or "task\tNOTE\ttext".
std::string one_line(std::string s) {
  for (char& c : s) c = c == '\n' ? ' ' : c;
  return s;
}

// Tasks first, first + step, ... of the share.
template <typename Emit>
void run_share(int task_count, int first, int step, const PoolNotedTask& work, Emit emit) {
  for (int i = first; i < task_count; i += step) {
    const PoolNote note = [&](const std::string& text) {
      emit(std::to_string(i) + "\tNOTE\t" + one_line(text) + "\n");
    };
    try {
      emit(std::to_string(i) + "\tOK\t" + one_line(work(i, note)) + "\n");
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
  void add(int t, bool u, std::string m) {
    if (t < task) *this = {t, u, std::move(m)};
  }
};

struct Line {
  int task = 0;
  std::string kind, text;
};
Line parse_line(const std::string& line) {
  const auto t1 = line.find('\t');
  const auto t2 = line.find('\t', t1 + 1);
  return {std::stoi(line.substr(0, t1)), line.substr(t1 + 1, t2 - t1 - 1), line.substr(t2 + 1)};
}

void rethrow(const Failure& f) {
  if (f.task == INT_MAX) return;
  if (f.user) throw UserError(f.message);
  throw std::runtime_error(f.message);
}

// One worker slot: its share is tasks w, w + jobs, ...; `next` is the first not yet finished.
struct Worker {
  pid_t pid = -1;
  int fd = -1;
  bool open = false;     // its pipe is open
  bool stopped = false;  // its share stopped on a failure (USER, FAIL, or a death that fails)
  int next = 0;
  std::string partial;
};

}  // namespace

std::string death_text(const PoolDeath& death) {
  if (death.signal == 0) return "exit status " + std::to_string(death.exit_status);
  const char* abbrev = ::sigabbrev_np(death.signal);
  return "signal " + std::to_string(death.signal) +
         (abbrev ? std::string(" (SIG") + abbrev + ")" : std::string());
}

void run_process_pool(int task_count, int jobs, const PoolTask& work, const PoolResult& on_result) {
  run_process_pool(task_count, jobs, [&](int task, const PoolNote&) { return work(task); },
                   on_result, {});
}

void run_process_pool(int task_count, int jobs, const PoolNotedTask& work,
                      const PoolResult& on_result, const PoolOptions& options) {
  if (task_count <= 0) return;
  jobs = std::max(1, std::min(jobs, task_count));
  Failure failure;
  const auto take = [&](const Line& l) {
    if (l.kind == "OK") {
      on_result(l.task, l.text);
    } else if (l.kind != "NOTE") {
      failure.add(l.task, l.kind == "USER", l.text);
    }
  };
  if (jobs == 1 && !options.isolate) {
    run_share(task_count, 0, 1, work, [&](const std::string& line) {
      const Line l = parse_line(line.substr(0, line.size() - 1));
      if (l.kind != "NOTE") take(l);
    });
    rethrow(failure);
    return;
  }

  const SignalGuard signals;
  std::vector<Worker> workers(static_cast<std::size_t>(jobs));
  // Forks worker w for its share from task `first`.
  const auto spawn = [&](int w, int first) {
    std::fflush(nullptr);  // nothing buffered may be written twice by the children
    int fd[2];
    if (::pipe(fd) != 0) throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
    const pid_t pid = ::fork();
    if (pid < 0) throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
    if (pid == 0) {
      signals.restore_in_child();
      ::close(fd[0]);
      for (const Worker& other : workers) {
        if (other.open) ::close(other.fd);
      }
      run_share(task_count, first, jobs, work,
                [&](const std::string& line) { write_all(fd[1], line); });
      ::close(fd[1]);
      ::_exit(0);
    }
    ::close(fd[1]);
    Worker& worker = workers[static_cast<std::size_t>(w)];
    worker.pid = pid;
    worker.fd = fd[0];
    worker.open = true;
    worker.next = first;
    worker.partial.clear();
  };
  // Forwards, then waits: no worker may outlive the parent or write after it.
  const auto interrupt = [&](int signal_number) {
    for (const Worker& w : workers) {
      if (w.pid > 0) ::kill(w.pid, signal_number);
    }
    for (Worker& w : workers) {
      if (w.open) ::close(w.fd);
      if (w.pid > 0) ::waitpid(w.pid, nullptr, 0);
    }
    throw Interrupted(signal_number);
  };
  std::map<int, std::string> notes;  // task -> its last note
  std::map<int, int> deaths;         // task -> workers that died on it
  // Worker w's pipe ended: reaped, and replaced when it died with its share unfinished and
  // on_death says so.
  const auto ended = [&](int w) {
    Worker& worker = workers[static_cast<std::size_t>(w)];
    ::close(worker.fd);
    worker.open = false;
    int status = 0;
    ::waitpid(worker.pid, &status, 0);
    worker.pid = -1;
    const bool signalled = WIFSIGNALED(status);
    const int signal_number = signalled ? WTERMSIG(status) : 0;
    if (signal_number == SIGINT || signal_number == SIGTERM) interrupt(signal_number);
    const bool clean = !signalled && WIFEXITED(status) && WEXITSTATUS(status) == 0;
    if (worker.stopped || (clean && worker.next >= task_count)) return;
    PoolDeath death;
    death.task = worker.next;
    death.note = notes.count(death.task) ? notes[death.task] : "";
    death.signal = signal_number;
    death.exit_status = WIFEXITED(status) ? WEXITSTATUS(status) : 0;
    if (death.task >= task_count) {  // after its last task: nothing of it to redo
      failure.add(INT_MAX - 1, false,
                  "a worker process died after its tasks: " + death_text(death));
      return;
    }
    death.deaths = ++deaths[death.task];
    notes.erase(death.task);
    const AfterDeath after = options.on_death ? options.on_death(death) : AfterDeath::kFail;
    if (after == AfterDeath::kFail) {
      worker.stopped = true;
      failure.add(death.task, false,
                  "a worker process died running task " + std::to_string(death.task) + ": " +
                      death_text(death));
      return;
    }
    const int first = after == AfterDeath::kRetry ? death.task : death.task + jobs;
    if (first < task_count) spawn(w, first);
  };

  for (int w = 0; w < jobs; ++w) spawn(w, w);
  while (true) {
    std::vector<pollfd> p;
    std::vector<int> which;
    for (int w = 0; w < jobs; ++w) {
      if (workers[w].open) p.push_back({workers[w].fd, POLLIN, 0}), which.push_back(w);
    }
    if (p.empty()) break;
    if (!signals.wait_for_input(p)) interrupt(signals.received());
    for (std::size_t k = 0; k < p.size(); ++k) {
      if (!(p[k].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      const int w = which[k];
      Worker& worker = workers[static_cast<std::size_t>(w)];
      char buffer[65536];
      const ssize_t n = ::read(worker.fd, buffer, sizeof(buffer));
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) {
        ended(w);
        continue;
      }
      worker.partial.append(buffer, static_cast<std::size_t>(n));
      std::size_t eol;
      while ((eol = worker.partial.find('\n')) != std::string::npos) {
        const Line l = parse_line(worker.partial.substr(0, eol));
        worker.partial.erase(0, eol + 1);
        if (l.kind == "NOTE") {
          notes[l.task] = l.text;
          continue;
        }
        notes.erase(l.task);
        worker.next = l.task + jobs;
        worker.stopped = l.kind != "OK";
        take(l);
      }
    }
  }
  rethrow(failure);
}

}  // namespace sm7::app
