// The committed baselines gate every shipped method: each method of the registry has its baseline
// in bench/ (bench/baseline.json for paper, bench/baseline_<name>.json for the others) whose suite
// is that method's, and .ci/run runs that method's bench against it with the baseline's own
// conditions and trials (a run of another suite would be refused, app/bench/gate.hpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "app/bench/measure.hpp"
#include "controller/method_registry.hpp"
#include "support_cli.hpp"

namespace sm7::bench {
namespace {

using Json = nlohmann::ordered_json;
namespace fs = std::filesystem;

const fs::path kSource(SM7_SOURCE_DIR);

std::string baseline_file(const std::string& method) {
  return method == "paper" ? "bench/baseline.json" : "bench/baseline_" + method + ".json";
}

// The line of .ci/run that names `--baseline file`, or "".
std::string ci_line_of(const std::string& file) {
  std::istringstream ci(app::testing::read_text(kSource / ".ci/run"));
  for (std::string line; std::getline(ci, line);) {
    if (line.rfind("#", 0) != 0 && line.find("--baseline " + file) != std::string::npos)
      return line;
  }
  return "";
}

TEST(Baselines, EveryShippedMethodIsGatedInCi) {
  const std::vector<std::string> suite = bench_suite();
  for (const auto& m : controller::method_registry()) {
    const std::string file = baseline_file(m.name);
    ASSERT_TRUE(fs::is_regular_file(kSource / file)) << m.name << ": no " << file;
    const Json doc = Json::parse(app::testing::read_text(kSource / file));
    const Json& s = doc.at("suite");
    // paper's suite has no method key (as it always was); every other names its method.
    if (m.name == "paper") {
      EXPECT_FALSE(s.contains("method")) << file;
    } else {
      EXPECT_EQ(s.value("method", ""), m.name) << file;
    }
    std::string conditions;
    for (const auto& c : s.at("conditions")) {
      EXPECT_NE(std::find(suite.begin(), suite.end(), c.get<std::string>()), suite.end()) << c;
      conditions += (conditions.empty() ? "" : ",") + c.get<std::string>();
    }
    EXPECT_EQ(doc.at("conditions").size(), s.at("conditions").size()) << file;

    const std::string line = ci_line_of(file);
    ASSERT_FALSE(line.empty()) << ".ci/run does not gate " << m.name << " against " << file;
    EXPECT_NE(line.find("build/sm7sim bench "), std::string::npos) << line;
    if (m.name != "paper") {
      EXPECT_NE(line.find("--method " + m.name + " "), std::string::npos) << line;
    }
    // A reduced suite states its conditions and trials; the full one is the command's default.
    if (s.at("conditions").size() < suite.size()) {
      EXPECT_NE(line.find("--conditions " + conditions + " "), std::string::npos) << line;
    }
    const int trials = s.at("trials_per_condition").get<int>();
    if (trials != 3) {
      EXPECT_NE(line.find("--trials " + std::to_string(trials) + " "), std::string::npos) << line;
    }
  }
}

}  // namespace
}  // namespace sm7::bench
