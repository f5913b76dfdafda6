#include "app/infra/progress.hpp"

#include <unistd.h>

namespace sm7::app {

Progress::Style Progress::style_for_stderr() {
  Style s;
  s.terminal = ::isatty(STDERR_FILENO) == 1;
  return s;
}

Progress::Progress(std::string label, int total)
    : Progress(std::move(label), total, style_for_stderr()) {}

Progress::Progress(std::string label, int total, Style style)
    : label_(std::move(label)),
      total_(total),
      style_(style),
      start_(style_.now()),
      last_line_(start_) {}

Progress::~Progress() {
  finish();
}

std::string Progress::line(int done, const std::string& what, double elapsed) const {
  const double eta = done > 0 ? elapsed * (total_ - done) / done : 0.0;
  char buf[512];
  std::snprintf(buf, sizeof(buf), "%s: %d/%d (%s), %.0f s elapsed, ETA %.0f s", label_.c_str(),
                done, total_, what.c_str(), elapsed, eta);
  return buf;
}

void Progress::update(int done, const std::string& what) {
  if (finished_ || total_ <= 0) return;
  done_ = done;
  const auto now = style_.now();
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  if (style_.terminal) {
    std::fprintf(style_.stream, "\r\033[K%s", line(done, what, elapsed).c_str());
  } else {
    if (now - last_line_ < style_.interval) return;
    last_line_ = now;
    ++log_lines_;
    std::fprintf(style_.stream, "sm7sim: %s\n", line(done, what, elapsed).c_str());
  }
  std::fflush(style_.stream);
}

void Progress::finish() {
  if (finished_) return;
  finished_ = true;
  if (style_.terminal) {
    if (total_ > 0) std::fprintf(style_.stream, "\r\033[K");
  } else if (log_lines_ > 0) {
    const double elapsed = std::chrono::duration<double>(style_.now() - start_).count();
    std::fprintf(style_.stream, "sm7sim: %s: %d/%d finished in %.0f s\n", label_.c_str(), done_,
                 total_, elapsed);
  }
  std::fflush(style_.stream);
}

}  // namespace sm7::app
