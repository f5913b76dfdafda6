// A YAML file's aliases are counted, not expanded, before it is read: a file whose aliases make it
// larger than kMaxYamlValues values is refused (a few hundred bytes of nested ten-fold aliases
// stand for billions of values, which took minutes or all memory to read), naming the file and the
// line, exit 2, nothing written; a file within the bound reads as it did, aliases included.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "app/scenario/yaml_reader.hpp"
#include "support_cli.hpp"

namespace sm7::app {
namespace {

using namespace testing;  // run_cli, ScratchDir

// `levels` lines, each a list of ten aliases of the line before: 10^(levels + 1) values.
std::string alias_bomb(int levels) {
  std::string text = "a0: &a0 [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]\n";
  for (int i = 1; i <= levels; ++i) {
    text += "a" + std::to_string(i) + ": &a" + std::to_string(i) + " [";
    for (int k = 0; k < 10; ++k) text += (k ? ", *a" : "*a") + std::to_string(i - 1);
    text += "]\n";
  }
  return text;
}

// "v: [0, 0, ...]" of n zeros: the map, its key, the list and n scalars are n + 3 values.
std::string flat_list(long n) {
  std::string text = "v: [";
  for (long i = 0; i < n; ++i) text += i ? ", 0" : "0";
  return text + "]\n";
}

TEST(YamlAliasBound, TheCountIsExactAtTheBound) {
  const ScratchDir dir("yaml-bound");
  EXPECT_NO_THROW(YamlValue::load_file(dir.write("at.yaml", flat_list(kMaxYamlValues - 3)).string()));
  EXPECT_THROW(YamlValue::load_file(dir.write("over.yaml", flat_list(kMaxYamlValues - 2)).string()),
               UserError);
  // An alias counts everything its anchor holds: the anchored list is 1 + 1000 values, each of the
  // k aliases 1001 more, besides the top map (1), the two keys (2) and b's list (1).
  const auto aliased = [](long k) {
    std::string text = "a: &a [0";
    for (int i = 1; i < 1000; ++i) text += ", 0";
    text += "]\nb: [*a";
    for (long i = 1; i < k; ++i) text += ", *a";
    return text + "]\n";
  };
  const long fits = (kMaxYamlValues - 4 - 1001) / 1001;
  EXPECT_NO_THROW(YamlValue::load_file(dir.write("aliases.yaml", aliased(fits)).string()));
  EXPECT_THROW(YamlValue::load_file(dir.write("too_many.yaml", aliased(fits + 1)).string()),
               UserError);
}

TEST(YamlAliasBound, AliasesWithinTheBoundReadAsTheirAnchors) {
  const ScratchDir dir("yaml-aliases");
  const YamlValue root = YamlValue::load_file(
      dir.write("ok.yaml", "base: &b {x_mm: 1.5, y_mm: -2}\ncopy: *b\n").string());
  EXPECT_EQ(root.at("copy").at("x_mm").number(), 1.5);
  EXPECT_EQ(root.at("copy").at("y_mm").number(), -2.0);
}

TEST(YamlAliasBound, AScenarioAndASweepSpecOfNestedAliasesAreRefused) {
  const ScratchDir dir("yaml-bomb");
  for (const char* command : {"run", "sweep"}) {
    SCOPED_TRACE(command);
    const auto file = dir.write(std::string(command) + ".yaml", alias_bomb(9));
    const auto out = dir / (std::string(command) + "-out");
    const auto r = run_cli(std::string(command) + " " + file.string() + " -o " + out.string());
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find(file.string() + ":"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("expected at most " + std::to_string(kMaxYamlValues) + " values"),
              std::string::npos)
        << r.err;
    EXPECT_FALSE(std::filesystem::exists(out));
  }
}

}  // namespace
}  // namespace sm7::app
