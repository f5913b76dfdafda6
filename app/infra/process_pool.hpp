#pragma once
// A small pool of worker processes on one machine: task i runs in worker i mod jobs, each worker a
// fork of the caller (its own MuJoCo world and OSMesa context: llvmpipe shares one rasterizer among
// the contexts of a process, so threads would queue on it). Each task returns one line of text,
// handed to on_result in the parent as it arrives. jobs == 1 runs in the calling process, unless
// PoolOptions::isolate asks for a worker.
//
// A task that throws stops its worker; once every worker has finished, the failure of the lowest
// task index is rethrown in the parent: a UserError as a UserError (bad input, exit status 2),
// anything else as std::runtime_error. Across machines, use an existing scheduler (docs/datasets.md).
//
// A worker that dies (a signal, or an exit before its share is done) is handed to
// PoolOptions::on_death with the task it was running and that task's last note (a line the task
// leaves for the parent while it runs, e.g. which part it is in); the caller says whether a
// replacement worker runs that task again, goes on with the next task of the share, or the task
// fails as if it had thrown. Without on_death it fails. The pool retries only what on_death asks:
// a caller that retries must change something each time (PoolDeath::deaths counts), or the task
// dies again.
//
// SIGINT and SIGTERM sent to the parent alone (as Slurm and CI runners do) are forwarded to every
// worker; the parent waits for them all and throws Interrupted, so no worker outlives it and the
// caller writes no output. A worker ended by SIGINT or SIGTERM interrupts the pool the same way.
// Workers start with the default actions of both signals.
#include <functional>
#include <string>

namespace sm7::app {

// What a task leaves for the parent while it runs (one line; newlines become spaces): it stands
// until the task's next note or its result. In the calling process (jobs == 1) it goes nowhere.
using PoolNote = std::function<void(const std::string& note)>;
using PoolTask = std::function<std::string(int task)>;
using PoolNotedTask = std::function<std::string(int task, const PoolNote& note)>;
using PoolResult = std::function<void(int task, const std::string& line)>;

// A worker that died while running `task`.
struct PoolDeath {
  int task = 0;
  std::string note;     // the task's last note, "" when it left none
  int signal = 0;       // the signal that ended the worker, 0 when it exited
  int exit_status = 0;  // its exit status when no signal ended it
  int deaths = 0;       // workers that died on this task so far, this one included
};
// "signal 11 (SIGSEGV)" or "exit status 3": how a worker ended.
std::string death_text(const PoolDeath& death);

enum class AfterDeath {
  kRetry,  // a replacement runs the task again, then the rest of the share
  kSkip,   // a replacement goes on with the share's next task (the caller has the task's outcome)
  kFail,   // the task fails (std::runtime_error naming it and death_text) and the share stops
};

struct PoolOptions {
  bool isolate = false;  // workers even for jobs == 1
  // Called in the parent when a worker dies; before a replacement is forked, so what it records
  // is the replacement's to see.
  std::function<AfterDeath(const PoolDeath&)> on_death;
};

void run_process_pool(int task_count, int jobs, const PoolTask& work, const PoolResult& on_result);
void run_process_pool(int task_count, int jobs, const PoolNotedTask& work,
                      const PoolResult& on_result, const PoolOptions& options);

}  // namespace sm7::app
