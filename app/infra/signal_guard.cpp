#include "app/infra/signal_guard.hpp"

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <string>

namespace sm7::app {
namespace {

volatile sig_atomic_t g_signal = 0;
extern "C" void record_signal(int signal_number) {
  g_signal = signal_number;
}

}  // namespace

SignalGuard::SignalGuard() {
  g_signal = 0;
  struct sigaction action {};
  action.sa_handler = record_signal;
  sigemptyset(&action.sa_mask);
  ::sigaction(SIGINT, &action, &old_int_);
  ::sigaction(SIGTERM, &action, &old_term_);
  sigset_t block;
  sigemptyset(&block);
  sigaddset(&block, SIGINT);
  sigaddset(&block, SIGTERM);
  ::sigprocmask(SIG_BLOCK, &block, &old_mask_);
}

SignalGuard::~SignalGuard() {
  ::sigprocmask(SIG_SETMASK, &old_mask_, nullptr);
  ::sigaction(SIGINT, &old_int_, nullptr);
  ::sigaction(SIGTERM, &old_term_, nullptr);
}

bool SignalGuard::wait_for_input(std::vector<pollfd>& fds) const {
  if (g_signal) return false;
  const int r = ::ppoll(fds.data(), fds.size(), nullptr, &old_mask_);
  if (r < 0 && errno != EINTR) throw std::runtime_error(std::string("poll: ") + std::strerror(errno));
  return !g_signal;
}

int SignalGuard::received() const {
  return g_signal;
}

void SignalGuard::restore_in_child() const {
  ::sigaction(SIGINT, &old_int_, nullptr);
  ::sigaction(SIGTERM, &old_term_, nullptr);
  ::sigprocmask(SIG_SETMASK, &old_mask_, nullptr);
}

}  // namespace sm7::app
