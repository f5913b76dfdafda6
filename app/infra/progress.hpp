#pragma once
// Progress of a long run on stderr. On a terminal: one line redrawn in place, with an ETA. Anywhere
// else (a log file, Slurm, CI): a plain line every few seconds, and a last one when the run that
// printed them ends, so a batch log shows a run moving; a run shorter than the interval prints
// nothing.
#include <chrono>
#include <cstdio>
#include <string>

namespace sm7::app {

class Progress {
 public:
  // How progress is shown; the default is chosen from stderr.
  struct Style {
    bool terminal = false;  // redraw one line (\r) instead of writing log lines
    std::chrono::duration<double> interval = std::chrono::seconds(5);  // between log lines
    std::FILE* stream = stderr;
    // The time (tests give their own clock, to step it).
    std::chrono::steady_clock::time_point (*now)() = [] {
      return std::chrono::steady_clock::now();
    };
  };
  static Style style_for_stderr();

  Progress(std::string label, int total);
  Progress(std::string label, int total, Style style);
  ~Progress();
  // `done` of `total` finished; `what` names the last one.
  void update(int done, const std::string& what);
  void finish();

 private:
  std::string line(int done, const std::string& what, double elapsed) const;

  std::string label_;
  int total_;
  Style style_;
  bool finished_ = false;
  int done_ = 0;
  int log_lines_ = 0;
  std::chrono::steady_clock::time_point start_, last_line_;
};

}  // namespace sm7::app
