// Progress: on a terminal one redrawn line; elsewhere (a log, Slurm, CI) plain lines, at most one per
// interval, and a closing line only when some were written.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "app/infra/progress.hpp"

namespace sm7::app {
namespace {

// What a Progress with `style` writes for `updates` updates of `total` (and its finish).
std::string written(Progress::Style style, int total, int updates) {
  char* buffer = nullptr;
  std::size_t size = 0;
  std::FILE* stream = open_memstream(&buffer, &size);
  style.stream = stream;
  {
    Progress progress("dataset small", total, style);
    for (int i = 1; i <= updates; ++i) progress.update(i, "sample " + std::to_string(i - 1));
  }
  std::fclose(stream);
  std::string out(buffer, size);
  std::free(buffer);
  return out;
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

TEST(Progress, WritesPlainLinesOutsideATerminal) {
  Progress::Style style;
  style.terminal = false;
  style.interval = std::chrono::seconds(0);  // a line for every update
  const std::string out = written(style, 3, 3);
  EXPECT_EQ(out.find('\r'), std::string::npos) << out;
  EXPECT_EQ(out.find('\033'), std::string::npos) << out;
  ASSERT_FALSE(out.empty());
  EXPECT_EQ(out.back(), '\n');
  const auto lines = lines_of(out);
  ASSERT_EQ(lines.size(), 4u) << out;  // three updates and the closing line
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(lines[i].rfind("sm7sim: dataset small: " + std::to_string(i + 1) + "/3 (sample " +
                                 std::to_string(i) + ")",
                             0),
              0u)
        << lines[i];
    EXPECT_NE(lines[i].find("ETA"), std::string::npos) << lines[i];
  }
  EXPECT_EQ(lines[3].rfind("sm7sim: dataset small: 3/3 finished in ", 0), 0u) << lines[3];
}

// A clock the test steps by hand.
std::chrono::steady_clock::time_point fake_time;
std::chrono::steady_clock::time_point fake_now() {
  return fake_time;
}

TEST(Progress, WritesNoMoreThanOneLinePerInterval) {
  Progress::Style style;
  style.terminal = false;
  style.interval = std::chrono::seconds(1);
  style.now = &fake_now;
  // 20 updates 300 ms apart: a line is due at the first update 1 s or more after the last line
  // (or the start), so at 1.2, 2.4, 3.6, 4.8 and 6.0 s (updates 4, 8, 12, 16, 20), then the
  // closing line.
  char* buffer = nullptr;
  std::size_t size = 0;
  std::FILE* stream = open_memstream(&buffer, &size);
  style.stream = stream;
  fake_time = std::chrono::steady_clock::time_point();
  {
    Progress progress("dataset small", 20, style);
    for (int i = 1; i <= 20; ++i) {
      fake_time += std::chrono::milliseconds(300);
      progress.update(i, "sample " + std::to_string(i - 1));
    }
  }
  std::fclose(stream);
  const std::string out(buffer, size);
  std::free(buffer);
  const auto lines = lines_of(out);
  ASSERT_EQ(lines.size(), 6u) << out;
  int last_ms = 0;
  for (int k = 0; k < 5; ++k) {
    const int update = 4 * (k + 1);
    EXPECT_EQ(lines[k].rfind("sm7sim: dataset small: " + std::to_string(update) + "/20 ", 0), 0u)
        << lines[k];
    EXPECT_GE(300 * update - last_ms, 1000) << lines[k];  // never two lines within an interval
    last_ms = 300 * update;
  }
  EXPECT_EQ(lines[5], "sm7sim: dataset small: 20/20 finished in 6 s");

  // A run shorter than the interval: nothing at all, not even the closing line.
  style.interval = std::chrono::hours(1);
  style.now = Progress::Style().now;  // the steady clock
  EXPECT_EQ(written(style, 100, 100), "");
}

TEST(Progress, RedrawsOneLineOnATerminal) {
  Progress::Style style;
  style.terminal = true;
  const std::string out = written(style, 2, 2);
  EXPECT_EQ(out.find('\n'), std::string::npos) << out;
  EXPECT_NE(out.find("\r\033[Kdataset small: 2/2 (sample 1)"), std::string::npos) << out;
  EXPECT_EQ(out.substr(out.size() - 4), "\r\033[K");  // cleared when finished
}

}  // namespace
}  // namespace sm7::app
