#pragma once
// Other programs run from this one: running a program to its end.
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace sm7::app {

struct ProgramExit {
  bool started = false;  // false: not found, or not executable
  int code = -1;         // its exit status; 128 + N when killed by signal N
};

// Runs argv (argv[0] looked up in PATH when it holds no '/') with this process's environment plus
// `env` (NAME, value; replacing a variable of that name) and waits for it. Its stdout goes to this
// process's stderr: what this program prints on stdout stays its own (the paper's table). SIGINT or
// SIGTERM meanwhile is passed on to it; once it has ended, Interrupted is thrown.
//
// on_report: when given, the program may report its progress: a pipe's write end is open in it, its
// number in the environment variable kReportFdVariable, and each line it writes there is handed to
// on_report (without its newline) as it arrives.
inline constexpr const char* kReportFdVariable = "SM7_REPORT_FD";
ProgramExit run_program(const std::vector<std::string>& argv,
                        const std::vector<std::pair<std::string, std::string>>& env,
                        const std::function<void(const std::string&)>& on_report = {});

}  // namespace sm7::app
