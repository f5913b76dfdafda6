#include "app/infra/progress.hpp"

#include <unistd.h>

#include <cstdio>

namespace sm7::app {

Progress::Progress(std::string label, int total)
    : label_(std::move(label)),
      total_(total),
      enabled_(::isatty(STDERR_FILENO) == 1),
      start_(std::chrono::steady_clock::now()) {}

Progress::~Progress() {
  finish();
}

void Progress::update(int done, const std::string& what) {
  if (!enabled_ || total_ <= 0) return;
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double eta = done > 0 ? elapsed * (total_ - done) / done : 0.0;
  std::fprintf(stderr, "\r\033[K%s: %d/%d (%s), %.0f s elapsed, ETA %.0f s", label_.c_str(), done,
               total_, what.c_str(), elapsed, eta);
  std::fflush(stderr);
}

void Progress::finish() {
  if (!enabled_ || finished_) return;
  finished_ = true;
  std::fprintf(stderr, "\r\033[K");
  std::fflush(stderr);
}

}  // namespace sm7::app
