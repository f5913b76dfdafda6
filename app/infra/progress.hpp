#pragma once
// Progress of a long run on stderr, only when stderr is a terminal (logs and CI stay clean).
#include <chrono>
#include <string>

namespace sm7::app {

class Progress {
 public:
  Progress(std::string label, int total);
  ~Progress();
  // `done` of `total` finished; `what` names the last one. Redraws one line with an ETA.
  void update(int done, const std::string& what);
  void finish();

 private:
  std::string label_;
  int total_;
  bool enabled_;
  bool finished_ = false;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace sm7::app
