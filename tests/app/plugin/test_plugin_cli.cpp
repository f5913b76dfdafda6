// Method plug-ins through the real sm7sim: `methods` lists the built-in methods and a loaded
// library's with their source and schema (text and --json), a library loaded twice adds nothing,
// and every library that cannot be used stops the command with exit 2, naming the file and the
// reason, before any output is written (--plugin, a scenario's and a sweep spec's `plugins`).
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "controller/method_plugin.hpp"
#include "controller/method_registry.hpp"
#include "support_cli.hpp"

namespace sm7::app {
namespace {

using namespace testing;  // run_cli, ScratchDir, read_text, single_quoted, kPaperScene
namespace fs = std::filesystem;
using Json = nlohmann::json;

fs::path plugin(const std::string& name) {
  return fs::path(SM7_TEST_PLUGIN_DIR) / ("lib" + name + ".so");
}

std::string canonical_of(const fs::path& p) {
  return fs::canonical(p).string();
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

TEST(PluginCli, MethodsListsTheBuiltInOnesAndALoadedLibrarys) {
  const auto bare = run_cli("methods");
  ASSERT_EQ(bare.exit_code, 0) << bare.err;
  const auto lines = lines_of(bare.out);
  // The registry of this build is the independent account: one line per method, in its order.
  ASSERT_EQ(lines.size(), controller::method_registry().size()) << bare.out;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const controller::MethodSpec& spec = controller::method_registry()[i];
    EXPECT_EQ(lines[i].rfind(spec.name + " (built-in): ", 0), 0u) << lines[i];
    EXPECT_NE(lines[i].find(controller::known_parameters(spec)), std::string::npos) << lines[i];
  }

  const std::string good = canonical_of(plugin("good"));
  const auto with = run_cli("methods --plugin " + single_quoted(plugin("good")));
  ASSERT_EQ(with.exit_code, 0) << with.err;
  const auto more = lines_of(with.out);
  ASSERT_EQ(more.size(), lines.size() + 2) << with.out;
  EXPECT_EQ(std::vector<std::string>(more.begin(), more.begin() + lines.size()), lines);
  EXPECT_EQ(more[lines.size()].rfind("mylab_recency (" + good + "): ", 0), 0u) << more.back();
  EXPECT_NE(more[lines.size()].find("half_life_samples (number in [0.5, 1000], default 4)"),
            std::string::npos)
      << more[lines.size()];
  EXPECT_EQ(more[lines.size() + 1].rfind("mylab_paper (" + good + "): ", 0), 0u);
  EXPECT_NE(more[lines.size() + 1].find("parameters: none"), std::string::npos);

  // The same library twice (by another spelling of its path): loaded once.
  const fs::path other_spelling = fs::path(SM7_TEST_PLUGIN_DIR) / "." / "libgood.so";
  const auto twice = run_cli("methods --plugin " + single_quoted(plugin("good")) + " --plugin " +
                             single_quoted(other_spelling) + " --json");
  ASSERT_EQ(twice.exit_code, 0) << twice.err;
  const Json doc = Json::parse(twice.out);
  EXPECT_EQ(doc.at("format"), "sm7sim-methods-1");
  ASSERT_EQ(doc.at("methods").size(), lines.size() + 2);
  ASSERT_EQ(doc.at("plugins").size(), 1u);
  const Json& p = doc.at("plugins")[0];
  EXPECT_EQ(p.at("path"), good);
  EXPECT_EQ(p.at("size_bytes").get<std::uintmax_t>(), fs::file_size(good));
  EXPECT_EQ(p.at("methods"), Json::array({"mylab_recency", "mylab_paper"}));
  const Json& recency = doc.at("methods")[lines.size()];
  EXPECT_EQ(recency.at("name"), "mylab_recency");
  EXPECT_EQ(recency.at("source"), good);
  ASSERT_EQ(recency.at("parameters").size(), 1u);
  const Json& h = recency.at("parameters")[0];
  EXPECT_EQ(h.at("key"), "half_life_samples");
  EXPECT_EQ(h.at("min"), 0.5);
  EXPECT_EQ(h.at("max"), 1000.0);
  EXPECT_EQ(h.at("whole"), false);
  EXPECT_EQ(h.at("default"), 4.0);
  EXPECT_EQ(doc.at("methods")[0].at("source"), "built-in");
}

// A command that must stop with exit 2, the message naming `words`, and leave no folder `out`.
void expect_refused(const std::string& args, const std::vector<std::string>& words,
                    const fs::path& out) {
  SCOPED_TRACE(args);
  const auto r = run_cli(args);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  for (const std::string& w : words)
    EXPECT_NE(r.err.find(w), std::string::npos) << w << "\n" << r.err;
  EXPECT_FALSE(fs::exists(out));
}

TEST(PluginCli, AnUnusableLibraryIsBadInputNamingTheFileAndTheReason) {
  const ScratchDir dir("plugin-errors");
  const fs::path out = dir / "out";
  const fs::path text = dir.write("not_a_library.so", "not an ELF file\n");
  struct Case {
    fs::path path;
    std::vector<std::string> words;
  };
  const std::vector<Case> cases = {
      {dir / "missing.so", {"missing.so", "no such file"}},
      {text, {"not_a_library.so", "not a loadable library"}},
      {plugin("no_methods"), {"libno_methods.so", "exports no 'sm7_method_plugin_methods'"}},
      {plugin("other_version"),
       {"libother_version.so", "built for method interface version 999",
        "this sm7sim has version " + std::to_string(SM7_METHOD_API_VERSION)}},
      {plugin("clash"), {"libclash.so", "two methods named 'paper'", "built-in"}},
      {plugin("bad_spec"), {"libbad_spec.so", "bad_default", "default"}},
  };
  for (const Case& c : cases) {
    expect_refused("methods --plugin " + single_quoted(c.path), c.words, out);
    // The same in a command that writes a folder: nothing is written.
    expect_refused("run " + single_quoted(kPaperScene) + " --figures none --plugin " +
                       single_quoted(c.path) + " -o " + single_quoted(out),
                   c.words, out);
  }
  // A clash refuses the library as a whole: its free name is not added either.
  const auto r = run_cli("methods --plugin " + single_quoted(plugin("clash")));
  EXPECT_EQ(r.out.find("clash_free"), std::string::npos) << r.out;
}

TEST(PluginCli, TheKeyOfAScenarioOrASweepSpecNamesTheFileAndTheEntry) {
  const ScratchDir dir("plugin-keys");
  const fs::path out = dir / "out";
  const std::string scene = read_text(kPaperScene);
  // Relative to the file's folder: found, and its method named in the same file.
  fs::copy_file(plugin("good"), dir / "libgood.so");
  const fs::path good = dir.write("good.yaml", scene +
                                                   "\nplugins: [libgood.so]\nmethod: {name: "
                                                   "mylab_recency, half_life_samples: 2000}\n");
  // The method's parameter is checked by the registry's schema: out of range, naming the key.
  expect_refused("run " + single_quoted(good) + " --figures none -o " + single_quoted(out),
                 {"good.yaml", "method.half_life_samples", "[0.5, 1000]"}, out);
  const fs::path missing = dir.write("missing.yaml", scene + "\nplugins: [nowhere/libx.so]\n");
  expect_refused("run " + single_quoted(missing) + " --figures none -o " + single_quoted(out),
                 {"missing.yaml", "plugins[0]", "nowhere/libx.so", "no such file"}, out);
  fs::copy_file(plugin("other_version"), dir / "libother.so");
  const fs::path other = dir.write("other.yaml", scene + "\nplugins: [libother.so]\n");
  expect_refused("run " + single_quoted(other) + " --figures none -o " + single_quoted(out),
                 {"other.yaml", "plugins[0]", "version 999"}, out);
  const fs::path empty = dir.write("empty.yaml", scene + "\nplugins: []\n");
  expect_refused("run " + single_quoted(empty) + " --figures none -o " + single_quoted(out),
                 {"empty.yaml", "plugins", "at least one"}, out);
  // A sweep spec's key, before its base scenario is read.
  fs::copy_file(kPaperScene, dir / "base.yaml");
  const fs::path spec = dir.write("spec.yaml",
                                  "scenario: base.yaml\nplugins: [libother.so]\nparameters:\n"
                                  "  - {key: method, values: [paper, mylab_recency]}\n");
  expect_refused("sweep " + single_quoted(spec) + " --figures none -o " + single_quoted(out),
                 {"spec.yaml", "plugins[0]", "version 999"}, out);
}

}  // namespace
}  // namespace sm7::app
