// No option takes an empty value: an unset variable in a job script (`--shard "$SHARD"`) is refused
// naming the option, exit 2, before anything is read or written, rather than taken as the option
// not given (which made every array task run the whole dataset or sweep).
#include <gtest/gtest.h>

#include <filesystem>
#include <ostream>
#include <string>

#include "support_cli.hpp"

namespace sm7::app {
namespace {

using namespace testing;  // run_cli, ScratchDir

struct EmptyValueCase {
  std::string name;     // the test's name
  std::string command;  // the command before the option, with {out} for the output folder
  std::string option;   // given the value ""
  std::string after;    // the rest of the command line, after the option's empty value
};

// What ctest's test list shows of a case (gtest prints an unknown type as its bytes).
void PrintTo(const EmptyValueCase& c, std::ostream* os) {
  *os << c.name;
}

class EmptyValue : public ::testing::TestWithParam<EmptyValueCase> {};

TEST_P(EmptyValue, IsRefusedNamingTheOption) {
  const EmptyValueCase& c = GetParam();
  const ScratchDir dir("empty-value");
  const std::filesystem::path out = dir / "out";
  const auto with_out = [&](std::string text) {
    if (const auto at = text.find("{out}"); at != std::string::npos)
      text.replace(at, 5, out.string());
    return text;
  };
  const auto r = run_cli(with_out(c.command) + " " + c.option + " '' " + with_out(c.after));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find(c.option + ": expected a value, got an empty one"), std::string::npos)
      << r.err;
  EXPECT_FALSE(std::filesystem::exists(out));
}

const std::string kSource = SM7_SOURCE_DIR;
INSTANTIATE_TEST_SUITE_P(
    EveryKindOfOption, EmptyValue,
    ::testing::Values(
        EmptyValueCase{"DatasetShard",
                       "dataset " + kSource + "/scenes/datasets/occlusion.yaml -o {out}",
                       "--shard"},
        EmptyValueCase{"SweepShard", "sweep " + kSource + "/scenes/studies/knowledge.yaml -o {out}",
                       "--shard"},
        EmptyValueCase{"SweepFrames",
                       "sweep " + kSource + "/scenes/studies/knowledge.yaml -o {out}", "--frames"},
        EmptyValueCase{"RunMethod", "run " + kPaperScene + " -o {out}", "--method"},
        EmptyValueCase{"PaperScenario", "paper -o {out}", "--scenario"},
        EmptyValueCase{"BenchConditions", "bench -o {out}", "--conditions"},
        EmptyValueCase{"GlBackend", "", "--gl", "run " + kPaperScene + " -o {out}"},
        EmptyValueCase{"Output", "run " + kPaperScene, "--out"}),
    [](const ::testing::TestParamInfo<EmptyValueCase>& info) { return info.param.name; });

// A flag takes no value and an option given a value is unaffected (the check is on values only).
TEST(EmptyValue, FlagsAndGivenValuesAreUnaffected) {
  const auto r = run_cli("dataset --help");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const auto bad = run_cli("dataset " + kSource +
                           "/scenes/datasets/occlusion.yaml -o /nonexistent/x --shard 3/2");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--shard: expected K/N"), std::string::npos) << bad.err;
}

}  // namespace
}  // namespace sm7::app
