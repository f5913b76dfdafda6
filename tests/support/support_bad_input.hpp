#pragma once
// The CLI's bad-input tests of scenario keys: a small valid scenario to break one thing in, and the
// one check every such case must pass (exit 2, one message naming the file, the key and what was
// expected, no output).
#include <string>

namespace sm7::app::testing {

// A small valid scenario: cameras `front` and `side` (each `fovy_deg: 18`, 640 × 480), a target and
// a 5-step trajectory; 20 lines.
extern const char* const kSmallScenario;

// `text` with its first `from` replaced by `to`; a test failure when `text` has no `from`.
std::string replace_once(std::string text, const std::string& from, const std::string& to);

// `sm7sim COMMAND 'FILE' EXTRA -o 'OUT'` with `yaml` in FILE exits 2 with one line on stderr that
// names FILE, `key` and `expected`, prints nothing on stdout and writes no OUT. `what` names the
// case in failures.
void expect_rejected(const std::string& command, const std::string& yaml, const char* what,
                     const char* key, const char* expected, const std::string& extra = "");

// A GoogleTest parameter name made from a case's description (letters and digits kept, the rest
// '_').
std::string param_name(const char* what);

}  // namespace sm7::app::testing
