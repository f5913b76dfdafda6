#include "support_crash.hpp"

#include <sys/resource.h>

#include <csignal>
#include <cstdlib>

namespace sm7::app::testing {

void die_by_signal(int signal_number) {
  const rlimit none{0, 0};
  ::setrlimit(RLIMIT_CORE, &none);
  ::signal(signal_number, SIG_DFL);  // not a sanitizer's handler: the signal itself
  ::raise(signal_number);
  std::abort();
}

}  // namespace sm7::app::testing
