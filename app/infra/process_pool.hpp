#pragma once
// A small pool of worker processes on one machine: task i runs in worker i mod jobs, each worker a
// fork of the caller (its own MuJoCo world and OSMesa context: llvmpipe shares one rasterizer among
// the contexts of a process, so threads would queue on it). Each task returns one line of text,
// handed to on_result in the parent as it arrives. jobs == 1 runs in the calling process.
//
// A task that throws stops its worker; once every worker has finished, the failure of the lowest
// task index is rethrown in the parent: a UserError as a UserError (bad input, exit status 2),
// anything else as std::runtime_error. Across machines, use an existing scheduler (docs/datasets.md).
//
// SIGINT and SIGTERM sent to the parent alone (as Slurm and CI runners do) are forwarded to every
// worker; the parent waits for them all and throws Interrupted, so no worker outlives it and the
// caller writes no output. Workers start with the default actions of both signals.
#include <functional>
#include <string>

namespace sm7::app {

using PoolTask = std::function<std::string(int task)>;
using PoolResult = std::function<void(int task, const std::string& line)>;

void run_process_pool(int task_count, int jobs, const PoolTask& work, const PoolResult& on_result);

}  // namespace sm7::app
