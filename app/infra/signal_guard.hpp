#pragma once
// SIGINT and SIGTERM held while a parent waits for the processes it started (the worker pool, the
// figure scripts): recorded instead of ending the process, so the parent can pass the signal on,
// wait for its children and exit with nothing of theirs left running or writing after it.
#include <poll.h>
#include <signal.h>

#include <vector>

namespace sm7::app {

// While it lives: SIGINT and SIGTERM are recorded instead of ending the process, and blocked except
// inside wait_for_input (so a signal cannot slip in between a check and the wait). One at a time.
class SignalGuard {
 public:
  SignalGuard();
  ~SignalGuard();
  SignalGuard(const SignalGuard&) = delete;
  SignalGuard& operator=(const SignalGuard&) = delete;

  // poll with the two signals let through; false when one arrived.
  bool wait_for_input(std::vector<pollfd>& fds) const;
  // The signal that arrived (0: none).
  int received() const;
  // What a forked child must do first: the caller's actions and mask back.
  void restore_in_child() const;
  // The caller's signal mask, for a program spawned while the guard lives.
  const sigset_t& caller_mask() const { return old_mask_; }

 private:
  struct sigaction old_int_ {
  }, old_term_{};
  sigset_t old_mask_{};
};

}  // namespace sm7::app
