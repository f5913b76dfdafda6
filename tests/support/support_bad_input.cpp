#include "support_bad_input.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <filesystem>

#include "support_cli.hpp"

namespace sm7::app::testing {

const char* const kSmallScenario = R"(name: small
seed: 3
cameras:
  - name: front
    position_mm: [2650, -50, 800]
    look_at_mm: [450, -50, 200]
    fovy_deg: 18
    resolution_px: [640, 480]
  - name: side
    position_mm: [2300, 900, 700]
    look_at_mm: [450, -50, 200]
    fovy_deg: 18
    resolution_px: [640, 480]
target:
  position_mm: [512.949, -243.686, 132.3]
trajectory:
  steps: 5
  start: {theta1_deg: 40, theta2_deg: -95, d3_mm: 40, theta4_deg: 55}
  approach_mm: [510, -240, 135]
)";

std::string replace_once(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "test bug: '" << from << "' not in the scenario";
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

void expect_rejected(const std::string& command, const std::string& yaml, const char* what,
                     const char* key, const char* expected, const std::string& extra) {
  namespace fs = std::filesystem;
  SCOPED_TRACE(command + " " + extra);
  const ScratchDir dir("bad-input");
  const fs::path file = dir.write("bad.yaml", yaml);
  const fs::path out = dir / "out";
  const auto r = run_cli(command + " '" + file.string() + "' " + extra + " -o '" + out.string() + "'");
  EXPECT_EQ(r.exit_code, 2) << what << "\n" << r.err;
  EXPECT_NE(r.err.find(file.string()), std::string::npos) << what << ": no file name in: " << r.err;
  EXPECT_NE(r.err.find(key), std::string::npos) << what << ": no key '" << key << "' in: " << r.err;
  EXPECT_NE(r.err.find(expected), std::string::npos)
      << what << ": no '" << expected << "' in: " << r.err;
  // One message: a single line on stderr.
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(fs::exists(out)) << what << ": output written";
  EXPECT_TRUE(r.out.empty()) << r.out;
}

std::string param_name(const char* what) {
  std::string name = what;
  for (char& ch : name) ch = std::isalnum(static_cast<unsigned char>(ch)) ? ch : '_';
  return name;
}

}  // namespace sm7::app::testing
