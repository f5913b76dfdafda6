// Every kind of bad scenario input, through the real CLI: one clear message naming the file, the key
// and what was expected; exit status 2; and no output written.
#include <gtest/gtest.h>

#include <filesystem>
#include <ostream>

#include "support_bad_input.hpp"
#include "support_cli.hpp"

namespace sm7::app {
namespace {

using testing::run_cli;
using testing::ScratchDir;
namespace fs = std::filesystem;

// A small valid scenario; each case below breaks one thing in it.
const std::string kValid = testing::kSmallScenario;

std::string replace(const std::string& text, const std::string& from, const std::string& to) {
  return testing::replace_once(text, from, to);
}

struct Case {
  const char* what;
  std::string yaml;
  const char* key;       // must appear in the message
  const char* expected;  // a fragment of the "expected ..." part
};
// What ctest's test list shows of a case (gtest prints a type it does not know as its bytes).
void PrintTo(const Case& c, std::ostream* os) { *os << c.what; }

class ScenarioErrors : public ::testing::TestWithParam<Case> {};

// Every command that reads a scenario rejects it the same way.
void expect_rejected(const Case& c, const std::string& command) {
  testing::expect_rejected(command, c.yaml, c.what, c.key, c.expected);
}

TEST_P(ScenarioErrors, ExitTwoNamingFileAndKeyWithNoOutput) {
  expect_rejected(GetParam(), "render");
  expect_rejected(GetParam(), "run");
}

INSTANTIATE_TEST_SUITE_P(
    Cli, ScenarioErrors,
    ::testing::Values(
        Case{"unknown key", replace(kValid, "seed: 3", "seed: 3\ncolour: red"), "colour",
             "known keys"},
        Case{"unknown nested key",
             replace(kValid, "fovy_deg: 18\n    resolution_px: [640, 480]\n  - name: side",
                     "fovy_deg: 18\n    zoom: 2\n    resolution_px: [640, 480]\n  - name: side"),
             "cameras[0].zoom", "known keys"},
        Case{"wrong type", replace(kValid, "fovy_deg: 18", "fovy_deg: wide"), "cameras[0].fovy_deg",
             "a number"},
        Case{"missing key",
             replace(kValid,
                     "    look_at_mm: [450, -50, 200]\n    fovy_deg: 18\n    resolution_px: [640, "
                     "480]\n  - name: side",
                     "    fovy_deg: 18\n    resolution_px: [640, 480]\n  - name: side"),
             "cameras[0].look_at_mm", "missing"},
        Case{"zero field of view", replace(kValid, "fovy_deg: 18", "fovy_deg: 0"),
             "cameras[0].fovy_deg", "(0, 179]"},
        Case{"negative field of view", replace(kValid, "fovy_deg: 18", "fovy_deg: -5"),
             "cameras[0].fovy_deg", "(0, 179]"},
        Case{"180 degree field of view", replace(kValid, "fovy_deg: 18", "fovy_deg: 180"),
             "cameras[0].fovy_deg", "(0, 179]"},
        Case{"field of view past the widest", replace(kValid, "fovy_deg: 18", "fovy_deg: 179.5"),
             "cameras[0].fovy_deg", "(0, 179]"},
        Case{"intrinsics with a field of view near 180 degrees",
             replace(kValid, "fovy_deg: 18",
                     "intrinsics: {fx_px: 0.01, fy_px: 0.01, cx_px: 319.5, cy_px: 239.5}"),
             "cameras[0].intrinsics.fx_px",
             "camera 'front' a field of view of at most 179 degrees across its image (this one's "
             "is 179.996)"},
        Case{"intrinsics with a vertical field of view past the widest",
             replace(kValid, "fovy_deg: 18",
                     "intrinsics: {fx_px: 3.5, fy_px: 2.0, cx_px: 319.5, cy_px: 239.5}"),
             "cameras[0].intrinsics.fy_px", "a field of view of at most 179 degrees"},
        Case{"misspelt required key", replace(kValid, "  approach_mm:", "  aproach_mm:"),
             "trajectory.aproach_mm", "(trajectory.approach_mm is missing: is this it, misspelt?)"},
        Case{"scenario name too long",
             replace(kValid, "name: small", "name: " + std::string(65, 'n')), "name",
             "a name of at most 64 characters"},
        Case{"camera looking away",
             replace(kValid, "look_at_mm: [450, -50, 200]", "look_at_mm: [4000, -50, 800]"),
             "cameras[0].look_at_mm", "sees the target"},
        Case{"zero resolution",
             replace(kValid, "resolution_px: [640, 480]", "resolution_px: [0, 480]"),
             "cameras[0].resolution_px[0]", "[1, 8192]"},
        Case{"joint target outside the limits",
             replace(kValid, "theta2_deg: -95", "theta2_deg: -150"), "trajectory.start.theta2_deg",
             "limits [-145, 145]"},
        Case{"stroke outside the limits", replace(kValid, "d3_mm: 40", "d3_mm: 250"),
             "trajectory.start.d3_mm", "limits [0, 200]"},
        Case{"one camera",
             replace(kValid,
                     "  - name: side\n    position_mm: [2300, 900, 700]\n    look_at_mm: [450, "
                     "-50, 200]\n    fovy_deg: 18\n    resolution_px: [640, 480]\n",
                     ""),
             "cameras", "at least 2 cameras"},
        Case{"unreachable target",
             replace(kValid, "position_mm: [512.949, -243.686, 132.3]",
                     "position_mm: [900, 0, 132.3]"),
             "target.position_mm", "can reach"},
        Case{"duplicate camera", replace(kValid, "name: side", "name: front"), "cameras[1].name",
             "no other camera"},
        Case{"not a number", replace(kValid, "seed: 3", "seed: [3]"), "seed", "whole number"},
        Case{"obstacle on no step", kValid + std::string("obstacles:\n  - {steps: []}\n"),
             "obstacles[0].steps", "at least one step"},
        Case{"every step occluded",
             kValid + std::string("obstacles:\n  - {steps: [0, 1, 2, 3, 4]}\n"), "obstacles",
             "some steps with vision data"},
        Case{"obstacle step out of range", kValid + std::string("obstacles:\n  - {steps: [7]}\n"),
             "obstacles[0].steps[0]", "[0, 4]"},
        Case{"obstacle for an unknown camera",
             kValid + std::string("obstacles:\n  - {region: B, type: 1, cameras: [top]}\n"),
             "obstacles[0].cameras[0]", "one of the scenario's cameras"},
        Case{"region and steps",
             kValid + std::string("obstacles:\n  - {region: A, type: 1, steps: [1]}\n"),
             "obstacles[0]", "either region"},
        Case{"unknown region", kValid + std::string("obstacles:\n  - {region: C, type: 1}\n"),
             "obstacles[0].region", "A (the middle"},
        Case{"approach out of reach",
             replace(kValid, "approach_mm: [510, -240, 135]", "approach_mm: [800, 0, 135]"),
             "trajectory.approach_mm", "reaches within its joint limits"},
        Case{"explicit trajectory outside the limits",
             replace(
                 kValid,
                 "  steps: 5\n  start: {theta1_deg: 40, theta2_deg: -95, d3_mm: 40, theta4_deg: "
                 "55}\n  approach_mm: [510, -240, 135]\n",
                 "  joints:\n    - {theta1_deg: 40, theta2_deg: -95, d3_mm: 40, theta4_deg: 55}\n"
                 "    - {theta1_deg: 20, theta2_deg: -80, d3_mm: 80, theta4_deg: 60}\n"
                 "    - {theta1_deg: 0, theta2_deg: -60, d3_mm: 120, theta4_deg: 400}\n"),
             "trajectory.joints[2].theta4_deg", "limits [-360, 360]"},
        Case{"malformed YAML", replace(kValid, "seed: 3", "seed: [3"), "bad.yaml",
             "not valid YAML"},
        // yaml-cpp itself accepts all of the following; each used to run with a silently
        // chosen value or end in an internal error.
        Case{"duplicate key in a camera",
             replace(kValid, "fovy_deg: 18\n    resolution_px: [640, 480]\n  - name: side",
                     "fovy_deg: 18\n    fovy_deg: 179\n    resolution_px: [640, 480]\n  - name: "
                     "side"),
             "cameras[0].fovy_deg", "each key once (it is given again here, first on line 7)"},
        Case{"duplicate top-level key", kValid + std::string("seed: 4\n"), "seed", "each key once"},
        Case{"duplicate map", kValid + std::string("target:\n  position_mm: [500, -240, 130]\n"),
             "target", "each key once"},
        Case{"second YAML document", kValid + std::string("---\nseed: 9\n"), "(top level)",
             "one YAML document"},
        Case{"list as a key", kValid + std::string("? [a, b]\n: 1\n"), "(a key)",
             "a plain name as the key"},
        Case{"map as a key inside a camera",
             replace(kValid, "    fovy_deg: 18\n    resolution_px: [640, 480]\n  - name: side",
                     "    fovy_deg: 18\n    ? {a: 1}\n    : 2\n    resolution_px: [640, 480]\n"
                     "  - name: side"),
             "cameras[0].(a key)", "a plain name as the key"},
        Case{"image over the pixel budget",
             replace(kValid, "resolution_px: [640, 480]", "resolution_px: [8192, 8192]"),
             "cameras[0].resolution_px", "at most 16777216 pixels"},
        Case{"seed above 2^62", replace(kValid, "seed: 3", "seed: 4611686018427387905"), "seed",
             "[0, 4611686018427387904]"},
        Case{"residual bound of zero", kValid + std::string("controller:\n  max_residual_px: 0\n"),
             "controller.max_residual_px", "a number in (0, 20] px"},
        Case{"residual bound past unreachable",
             kValid + std::string("controller:\n  max_residual_px: 25\n"),
             "controller.max_residual_px", "a number in (0, 20] px"},
        Case{"residual bound twice",
             kValid + std::string("controller:\n  max_residual_px: 3\n  max_residual_px: 4\n"),
             "controller.max_residual_px", "each key once"},
        Case{"unknown controller key", kValid + std::string("controller:\n  max_residual: 3\n"),
             "controller.max_residual", "one of the known keys"},
        Case{"unknown method", replace(kValid, "seed: 3", "seed: 3\nmethod: magic"), "method",
             "known methods (paper, weighted, refine, flattened, pinhole, changepoint)"},
        Case{"unknown method in a map",
             replace(kValid, "seed: 3", "seed: 3\nmethod: {name: magic, rounds: 2}"), "method.name",
             "known methods (paper, weighted"},
        Case{"unknown method parameter",
             replace(kValid, "seed: 3", "seed: 3\nmethod: {name: refine, round: 2}"),
             "method.round", "known keys (name, rounds, standoff_mm, tolerance_mm, weight)"},
        Case{"method parameter out of range",
             replace(kValid, "seed: 3", "seed: 3\nmethod: {name: refine, rounds: 11}"),
             "method.rounds", "rounds = 11 is not a whole number in [1, 10]"},
        Case{"method parameter not whole",
             replace(kValid, "seed: 3", "seed: 3\nmethod: {name: pinhole, grid: 2.5}"),
             "method.grid", "not a whole number in [2, 5]"},
        Case{"method parameter not a number",
             replace(kValid, "seed: 3", "seed: 3\nmethod: {name: weighted, peak: high}"),
             "method.peak", "a number"},
        Case{"hides_refinement not a boolean",
             replace(kValid, "  approach_mm: [510, -240, 135]\n",
                     "  approach_mm: [510, -240, 135]\nobstacles:\n  - {region: B, type: 2, "
                     "hides_refinement: maybe}\n"),
             "obstacles[0].hides_refinement", "true or false"}),
    [](const ::testing::TestParamInfo<Case>& param) {
      return testing::param_name(param.param.what);
    });

// A ',' outside any [list] or {map} is invalid YAML, refused at its line. yaml-cpp's own LoadAll never
// returns on it (it collects empty documents until memory runs out), so the program runs under
// timeout(1): a run that does not end in 60 s fails the test instead of hanging it.
TEST(ScenarioErrorsCli, StrayCommaIsInvalidYamlNotAHang) {
  const ScratchDir dir("scenario-comma");
  const struct {
    const char* what;
    std::string yaml;
    const char* line;
  } cases[] = {{"before the scenario", std::string(",\n") + kValid, "bad.yaml:1:"},
               {"after a flow list", std::string("[a],\n"), "bad.yaml:1:"},
               {"in a second document", kValid + std::string("---\n,\n"), "bad.yaml:21:"}};
  for (const auto& c : cases) {
    SCOPED_TRACE(c.what);
    const fs::path file = dir.write("bad.yaml", c.yaml);
    const fs::path out = dir / "out";
    const auto r = testing::run_program(
        "timeout", "60 '" SM7_CLI "' run '" + file.string() + "' -o '" + out.string() + "'");
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find(c.line), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("not valid YAML: unexpected ','"), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(fs::exists(out));
  }
}

// A path the filesystem itself cannot resolve is bad input too, named as the user gave it.
TEST(ScenarioErrorsCli, UnreadablePathsExitTwo) {
  const ScratchDir dir("scenario-paths");
  fs::create_symlink(dir / "loop_b.yaml", dir / "loop_a.yaml");
  fs::create_symlink(dir / "loop_a.yaml", dir / "loop_b.yaml");
  const std::string too_long = (dir / std::string(300, 'x')).string() + ".yaml";
  fs::create_directories(dir / "folder.yaml");
  for (const std::string& path :
       {(dir / "loop_a.yaml").string(), too_long, (dir / "folder.yaml").string()}) {
    const auto r = run_cli("run '" + path + "' -o '" + (dir / "out").string() + "'");
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find(path), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("expected a YAML file"), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("internal error"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir / "out"));
  }
}

// --method (run, paper, bench) and --methods (compare): an unknown method, parameter or value is
// exit 2 naming it and what is known, with nothing written.
TEST(ScenarioErrorsCli, BadMethodOnTheCommandLine) {
  const ScratchDir dir("scenario-method");
  const fs::path file = dir.write("ok.yaml", kValid);
  const std::string out = " -o '" + (dir / "out").string() + "'";
  struct Bad {
    const char* text;
    const char* expected;
  };
  for (const Bad& b : {Bad{"magic", "unknown method 'magic'; known: paper, weighted, refine"},
                       Bad{"refine:round=2", "has no parameter 'round'; its parameters: rounds"},
                       Bad{"refine:rounds=0", "rounds = 0 is not a whole number in [1, 10]"},
                       Bad{"refine:rounds", "expected key=value"},
                       Bad{"refine:rounds=two", "expected a finite number, got 'two'"},
                       Bad{"refine:rounds=2,rounds=3", "'rounds' given twice"},
                       Bad{"weighted:peak=nan", "expected a finite number"}}) {
    for (const std::string& command : std::vector<std::string>{
             "run '" + file.string() + "' --method '" + b.text + "'",
             "paper --scenario '" + file.string() + "' --method '" + b.text + "'",
             "bench --method '" + std::string(b.text) + "'",
             "compare '" + file.string() + "' --methods 'paper," + b.text + "'"}) {
      const auto r = run_cli(command + out);
      EXPECT_EQ(r.exit_code, 2) << command << ": " << r.err;
      EXPECT_NE(r.err.find(b.expected), std::string::npos) << command << ": " << r.err;
      EXPECT_FALSE(fs::exists(dir / "out")) << command;
    }
  }
}

// The bounds just inside: a name of 64 characters, intrinsics of 178.7 degrees across the image.
TEST(ScenarioErrorsCli, TheLongestNameAndTheWidestViewAreAccepted) {
  const ScratchDir dir("scenario-bounds");
  const fs::path file = dir.write(
      "ok.yaml",
      replace(replace(kValid, "name: small", "name: " + std::string(64, 'n')), "fovy_deg: 18",
              "intrinsics: {fx_px: 3.5, fy_px: 3.5, cx_px: 319.5, cy_px: 239.5}"));
  const auto r =
      run_cli("export-scene '" + file.string() + "' -o '" + (dir / "out").string() + "'");
  EXPECT_EQ(r.exit_code, 0) << r.err;
}

// A long --methods list: every distinct method passes, and a repeat is refused naming the item as
// given, however it is spelt (1.50 is 1.5) and however far back its first spelling stood.
TEST(ScenarioErrorsCli, RepeatedMethodInALongList) {
  const ScratchDir dir("scenario-methods");
  const fs::path file = dir.write("ok.yaml", kValid);
  std::string methods = "paper";
  const char* const quarters[] = {".0", ".25", ".5", ".75"};
  for (int i = 0; i < 3000; ++i)  // peaks 1, 1.25, ... 750.75
    methods += ",weighted:peak=" + std::to_string(1 + i / 4) + quarters[i % 4];
  for (const std::string repeat : {"weighted:peak=1.50", "paper", "weighted:peak=750.75"}) {
    const auto r = run_cli("compare '" + file.string() + "' --methods '" + methods + "," + repeat +
                           ",refine' -o '" + (dir / "out").string() + "'");
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find("--methods: " + repeat + " is given twice"), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("given twice"), r.err.rfind("given twice")) << "one message: " << r.err;
    EXPECT_FALSE(fs::exists(dir / "out"));
  }
}

// --seed has the range of a scenario's own seed, [0, 2^62]; nothing is saturated or wrapped.
TEST(ScenarioErrorsCli, SeedOutOfRangeOnTheCommandLine) {
  const ScratchDir dir("scenario-seed");
  const fs::path file = dir.write("ok.yaml", kValid);
  for (const char* seed : {"-1", "18446744073709551615", "18446744073709551616",
                           "99999999999999999999999", "4611686018427387905", "1e3", "0x10", ""}) {
    for (const char* command : {"run", "paper --scenario"}) {
      const auto r = run_cli(std::string(command) + " '" + file.string() + "' --seed '" + seed +
                             "' -o '" + (dir / "out").string() + "'");
      EXPECT_EQ(r.exit_code, 2) << command << " --seed " << seed << ": " << r.err;
      EXPECT_NE(r.err.find("--seed"), std::string::npos) << r.err;
      EXPECT_FALSE(fs::exists(dir / "out"));
    }
  }
}

// kValid has 5 steps: too few for region A type 11 (and others); paper refuses the base, naming
// the condition, before any trial.
TEST(ScenarioErrorsCli, PaperRefusesABaseThatCannotHostItsConditions) {
  const ScratchDir dir("scenario-short");
  const fs::path file = dir.write("short.yaml", kValid);
  const auto r = run_cli("paper --scenario '" + file.string() + "' --trials 1 -o '" +
                         (dir / "out").string() + "'");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find(file.string()), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("cannot host A_type_"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "out"));
}

TEST(ScenarioErrorsCli, MissingFile) {
  const ScratchDir dir("scenario");
  const auto r =
      run_cli("render '" + (dir / "nope.yaml").string() + "' -o '" + (dir / "out").string() + "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("nope.yaml: no such file"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "out"));
}

TEST(ScenarioErrorsCli, StepOutOfRange) {
  const ScratchDir dir("scenario");
  const fs::path file = dir.write("ok.yaml", kValid);
  const auto r =
      run_cli("render '" + file.string() + "' --step 5 -o '" + (dir / "out").string() + "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--step"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("0..4"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "out"));
}

TEST(ScenarioErrorsCli, UnknownSubcommandOrOptionExitsTwo) {
  EXPECT_EQ(run_cli("frobnicate").exit_code, 2);
  EXPECT_EQ(run_cli("render --no-such-option x").exit_code, 2);
}

}  // namespace
}  // namespace sm7::app
