#include "app/trial_pool.hpp"

#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <string>

namespace sm7::app {
namespace {

// Runs tasks[i] for i ≡ worker (mod jobs), handing each result (or failure) to emit as one line
// "index\tjson" (or "index\tERROR\tmessage").
template <typename Emit>
void run_share(const std::vector<Scenario>& scenarios, const std::vector<TrialTask>& tasks, int worker, int jobs,
               Emit emit) {
  std::unique_ptr<Cell> cell;  // one at a time: tasks come grouped by scenario
  int cell_scenario = -1;
  for (int i = worker; i < static_cast<int>(tasks.size()); i += jobs) {
    const TrialTask& t = tasks[i];
    try {
      if (t.scenario != cell_scenario) {
        cell.reset();
        cell = std::make_unique<Cell>(scenarios.at(t.scenario));
        cell_scenario = t.scenario;
      }
      emit(std::to_string(i) + "\t" + run_trial(*cell, t.trial).dump() + "\n");
    } catch (const std::exception& e) {
      std::string msg = e.what();
      for (char& c : msg) c = c == '\n' ? ' ' : c;
      emit(std::to_string(i) + "\tERROR\t" + msg + "\n");
      throw;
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

// Parses one result line into results; returns false for a worker's error line (message in error).
bool take_line(const std::string& line, std::vector<Json>& results, std::string& error) {
  const auto tab = line.find('\t');
  const int index = std::stoi(line.substr(0, tab));
  const std::string body = line.substr(tab + 1);
  if (body.rfind("ERROR\t", 0) == 0) {
    error = body.substr(6);
    return false;
  }
  results.at(index) = Json::parse(body);
  return true;
}

}  // namespace

std::vector<Json> run_trial_tasks(const std::vector<Scenario>& scenarios, const std::vector<TrialTask>& tasks,
                                  int jobs, const TrialDone& on_done) {
  std::vector<Json> results(tasks.size());
  int done = 0;
  std::string error;
  jobs = std::max(1, std::min<int>(jobs, static_cast<int>(tasks.size())));
  if (jobs == 1) {
    // In-process, through the same JSON text as the workers' results.
    run_share(scenarios, tasks, 0, 1, [&](const std::string& line) {
      if (!take_line(line.substr(0, line.size() - 1), results, error)) return;
      if (on_done) on_done(++done, tasks[std::stoi(line)]);
    });
    return results;
  }

  std::fflush(nullptr);  // nothing buffered may be written twice by the children
  std::vector<pid_t> pids;
  std::vector<int> fds;
  for (int w = 0; w < jobs; ++w) {
    int fd[2];
    if (::pipe(fd) != 0) throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
    const pid_t pid = ::fork();
    if (pid < 0) throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
    if (pid == 0) {
      ::close(fd[0]);
      for (int other : fds) ::close(other);
      int status = 0;
      try {
        run_share(scenarios, tasks, w, jobs, [&](const std::string& line) { write_all(fd[1], line); });
      } catch (...) {
        status = 1;
      }
      ::close(fd[1]);
      ::_exit(status);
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
    if (::poll(p.data(), p.size(), -1) < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error(std::string("poll: ") + std::strerror(errno));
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
        if (take_line(line, results, error) && on_done) on_done(++done, tasks[std::stoi(line)]);
      }
    }
  }
  bool failed = false;
  for (pid_t pid : pids) {
    int status = 0;
    ::waitpid(pid, &status, 0);
    failed = failed || !WIFEXITED(status) || WEXITSTATUS(status) != 0;
  }
  if (failed || done != static_cast<int>(tasks.size())) {
    throw std::runtime_error("a worker process failed" + (error.empty() ? std::string() : ": " + error));
  }
  return results;
}

}  // namespace sm7::app
