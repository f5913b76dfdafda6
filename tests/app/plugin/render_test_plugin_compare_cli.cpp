// A plug-in's methods run through `compare` beside the built-in paper method on the same
// observations: they place, give the same numbers twice (the second time in worker processes),
// the plug-in's copy of the paper method (mylab_paper, made from the installed headers) gives the
// built-in's numbers to the bit, and the folder's provenance.json names the library loaded. A scenario naming the plug-in and its method
// runs through `run` as --plugin and --method do.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>

#include "support_cli.hpp"

namespace sm7::app {
namespace {

using namespace testing;  // run_cli, ScratchDir, read_text, single_quoted
namespace fs = std::filesystem;
using Json = nlohmann::json;

const fs::path kPlugin = fs::path(SM7_TEST_PLUGIN_DIR) / "libgood.so";
const std::string kMinimal = std::string(SM7_SOURCE_DIR) + "/scenes/examples/minimal.yaml";

TEST(PluginCompareCli, APluginsMethodsRunBesideThePapersTheSameTwice) {
  const ScratchDir dir("plugin-compare");
  // b with worker processes: forked after the library is loaded, they run its methods as the
  // parent does.
  for (const auto& [out, jobs] : {std::pair{"a", "1"}, std::pair{"b", "2"}}) {
    const auto r =
        run_cli("compare " + single_quoted(kMinimal) + " --plugin " + single_quoted(kPlugin) +
                " --methods paper,mylab_recency:half_life_samples=3,mylab_paper "
                "--trials 2 --figures none --jobs " +
                std::string(jobs) + " -o " + single_quoted(dir / out));
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  for (const char* f : {"compare.json", "compare.csv"})
    EXPECT_EQ(read_text(dir / "a" / f), read_text(dir / "b" / f)) << f;
  const Json doc = Json::parse(read_text(dir / "a/compare.json"));
  const Json& ms = doc.at("conditions").at(0).at("methods");
  ASSERT_EQ(ms.size(), 3u);
  EXPECT_EQ(ms[1].at("method"), "mylab_recency:half_life_samples=3");
  for (const Json& m : ms) EXPECT_EQ(m.at("trials_placed"), 2) << m;
  // The same class on the same observations: equal to the bit, every statistic.
  EXPECT_EQ(ms[2].at("placement_error_rms_mm"), ms[0].at("placement_error_rms_mm"));
  // Recency weights are another W in (4)-(5): another fit, other numbers (a method that ignored
  // its weights would give the paper's).
  EXPECT_NE(ms[1].at("placement_error_rms_mm"), ms[0].at("placement_error_rms_mm"));

  const Json provenance = Json::parse(read_text(dir / "a/provenance.json"));
  ASSERT_EQ(provenance.at("plugins").size(), 1u);
  EXPECT_EQ(provenance.at("plugins")[0].at("path"), fs::canonical(kPlugin).string());
  EXPECT_EQ(provenance.at("plugins")[0].at("size_bytes").get<std::uintmax_t>(),
            fs::file_size(kPlugin));
}

TEST(PluginCompareCli, AScenarioNamesThePluginAndItsMethod) {
  const ScratchDir dir("plugin-scenario");
  fs::copy_file(kPlugin, dir / "libgood.so");
  const fs::path scene = dir.write(
      "recency.yaml", read_text(kMinimal) + "\nplugins: [libgood.so]\nmethod: mylab_recency\n");
  const auto from_file = run_cli("run " + single_quoted(scene) + " --trials 2 --figures none -o " +
                                 single_quoted(dir / "file"));
  ASSERT_EQ(from_file.exit_code, 0) << from_file.err;
  const auto from_options = run_cli(
      "run " + single_quoted(kMinimal) + " --plugin " + single_quoted(kPlugin) +
      " --method mylab_recency --trials 2 --figures none -o " + single_quoted(dir / "options"));
  ASSERT_EQ(from_options.exit_code, 0) << from_options.err;
  const Json a = Json::parse(read_text(dir / "file/result.json"));
  const Json b = Json::parse(read_text(dir / "options/result.json"));
  ASSERT_EQ(a.at("trials").size(), 2u);
  for (std::size_t t = 0; t < 2; ++t) {
    EXPECT_EQ(a["trials"][t].at("method"), "mylab_recency");
    EXPECT_EQ(a["trials"][t].at("placement_error_rms_mm"),
              b["trials"][t].at("placement_error_rms_mm"));
  }
}

TEST(PluginCompareCli, ASweepOverAPluginsMethodFromItsSpecAndItsBase) {
  const ScratchDir dir("plugin-sweep");
  fs::create_directories(dir / "lib");
  fs::create_directories(dir / "specs");
  fs::copy_file(kPlugin, dir / "lib/libgood.so");
  // The base names the plug-in relative to its own folder, the spec relative to its own: the same
  // library, loaded once; the points read the base's by its canonical path.
  dir.write("base.yaml", read_text(kMinimal) + "\nplugins: [lib/libgood.so]\n");
  const fs::path spec = dir.write("specs/spec.yaml",
                                  "scenario: ../base.yaml\nplugins: [../lib/libgood.so]\n"
                                  "parameters:\n  - {key: method, values: [paper, mylab_paper]}\n");
  const auto r =
      run_cli("sweep " + single_quoted(spec) + " --figures none -o " + single_quoted(dir / "out"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string csv = read_text(dir / "out/sweep.csv");
  EXPECT_NE(csv.find("mylab_paper"), std::string::npos) << csv;
  const Json provenance = Json::parse(read_text(dir / "out/provenance.json"));
  EXPECT_EQ(provenance.at("plugins").size(), 1u) << provenance.at("plugins");
}

}  // namespace
}  // namespace sm7::app
