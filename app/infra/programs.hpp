#pragma once
// Other programs run from this one: where this program's own file is (to find what ships beside it),
// and running a program to its end.
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace sm7::app {

// This program's file, from /proc/self/exe (symlinks resolved, so a program started through a link
// still finds what ships beside its real file); empty when the system does not say.
std::filesystem::path executable_path();

struct ProgramExit {
  bool started = false;  // false: not found, or not executable
  int code = -1;         // its exit status; 128 + N when killed by signal N
};

// Runs argv (argv[0] looked up in PATH when it holds no '/') with this process's environment plus
// `env` (NAME, value; replacing a variable of that name) and waits for it. Its stdout goes to this
// process's stderr: what this program prints on stdout stays its own (the paper's table).
ProgramExit run_program(const std::vector<std::string>& argv,
                        const std::vector<std::pair<std::string, std::string>>& env);

}  // namespace sm7::app
