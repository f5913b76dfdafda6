#pragma once
// Ending the calling process the way a crashing method or task does, for the tests of failure
// isolation: by the signal itself, not by a sanitizer's handler, and with no core file.

namespace sm7::app::testing {

[[noreturn]] void die_by_signal(int signal_number);

}  // namespace sm7::app::testing
