// A word that names no command is reported as an unknown command, with the list of commands, exit 2;
// a command's own positionals and a known command are not affected.
#include <gtest/gtest.h>

#include "support_cli.hpp"

namespace sm7::app {
namespace {

using namespace testing;  // run_cli

TEST(UnknownCommand, IsNamedWithTheListOfCommands) {
  for (const std::string args : {"bogus", "--version bogus", "bogus -o /nonexistent/x"}) {
    SCOPED_TRACE(args);
    const auto r = run_cli(args);
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.err.find("unknown command 'bogus'"), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("subcommand is required"), std::string::npos) << r.err;
    for (const char* command : {"paper", "run", "render", "export-scene", "fit-camera", "bench",
                                "dataset", "dataset-merge", "plot"})
      EXPECT_NE(r.err.find(std::string(" ") + command), std::string::npos) << command << r.err;
    EXPECT_EQ(r.out, "");
  }
}

TEST(UnknownCommand, KnownCommandsAndNoCommandAreUnaffected) {
  const auto help = run_cli("fit-camera --help");
  EXPECT_EQ(help.exit_code, 0) << help.err;
  EXPECT_NE(help.out.find("--samples"), std::string::npos) << help.out;
  const auto none = run_cli("");
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_EQ(none.err.find("unknown command"), std::string::npos) << none.err;
  // An extra positional of a known command is that command's error, not an unknown command.
  const auto extra = run_cli("fit-camera bogus");
  EXPECT_EQ(extra.exit_code, 2);
  EXPECT_EQ(extra.err.find("unknown command"), std::string::npos) << extra.err;
}

}  // namespace
}  // namespace sm7::app
