#pragma once
// Two kinds of failure, two exit codes (see README):
//   UserError     bad input: a malformed scenario, a missing file, an impossible request. The message
//                 names the file, the key (or line) and what was expected. Exit status 2.
//   anything else a bug or an environment failure, with context. Exit status 1.
#include <stdexcept>
#include <string>

namespace sm7::app {

struct UserError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace sm7::app
