// A program run by run_program reports its progress through the pipe named by SM7_REPORT_FD: each
// line reaches on_report whole and in order, however the program splits its writes, and a program
// that writes there nothing, or exits at once, ends as it would without it.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "app/infra/programs.hpp"

namespace sm7::app {
namespace {

std::vector<std::string> reports_of(const std::string& script, int& code) {
  std::vector<std::string> lines;
  const ProgramExit exit = run_program({"/bin/sh", "-c", script}, {},
                                       [&](const std::string& line) { lines.push_back(line); });
  EXPECT_TRUE(exit.started);
  code = exit.code;
  return lines;
}

TEST(ProgramReports, EachLineArrivesWholeAndInOrder) {
  int code = -1;
  // The second line in two writes, with a pause between: handed over once it is ended.
  const auto lines = reports_of(
      "printf '1\\tfirst\\n' >&$SM7_REPORT_FD; printf '2\\tsec' >&$SM7_REPORT_FD; sleep 0.1; "
      "printf 'ond\\n' >&$SM7_REPORT_FD; exit 3",
      code);
  EXPECT_EQ(code, 3);
  EXPECT_EQ(lines, (std::vector<std::string>{"1\tfirst", "2\tsecond"}));
}

TEST(ProgramReports, ASilentProgramEndsAsWithoutThePipe) {
  int code = -1;
  EXPECT_TRUE(reports_of("test -n \"$SM7_REPORT_FD\"", code).empty());
  EXPECT_EQ(code, 0);  // the variable was set
  const ProgramExit plain = run_program({"/bin/sh", "-c", "test -z \"$SM7_REPORT_FD\""}, {});
  EXPECT_EQ(plain.code, 0);  // and only with on_report
}

}  // namespace
}  // namespace sm7::app
