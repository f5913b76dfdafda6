#pragma once
// The kinds of failure and their exit codes (README):
//   UserError     bad input: a malformed scenario, a missing file, an impossible request. The message
//                 names the file, the key (or line) and what was expected. Exit status 2.
//   Interrupted   SIGINT or SIGTERM reached a parent of worker processes, which stopped them and
//                 wrote nothing. Exit status 128 + the signal, as a shell reports a killed command.
//   anything else a bug or an environment failure, with context. Exit status 1.
#include <stdexcept>
#include <string>

namespace sm7::app {

struct UserError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct Interrupted : std::runtime_error {
  explicit Interrupted(int signal_number)
      : std::runtime_error("interrupted by signal " + std::to_string(signal_number)),
        signal(signal_number) {}
  int signal;
};

}  // namespace sm7::app
