// Key paths into a scenario's YAML tree: parsing, and setting a key against the same edit made by
// hand in the file's text.
#include <gtest/gtest.h>

#include "app/sweep/key_path.hpp"

namespace sm7::app {
namespace {

const char* kBase = R"(cameras:
  - {name: a, position_mm: [1, 2, 3], fovy_deg: 18}
  - {name: b, position_mm: [4, 5, 6], fovy_deg: 18}
trajectory:
  start: {theta1_deg: 40}
  approach_mm: [510, -240, 135]
)";

// The same tree, compared as YAML text in one canonical (block) style.
std::string canonical(const YAML::Node& n) {
  YAML::Emitter e;
  e << YAML::Block << n;
  return e.c_str();
}
std::string canonical_text(const std::string& text) {
  // Re-read and re-emit without flow style, so that only the content is compared.
  YAML::Node n = YAML::Load(text);
  return canonical(YAML::Load(canonical(n)));
}
std::string edited(const std::string& path, const std::string& value_yaml) {
  YAML::Node root = YAML::Load(kBase);
  const auto p = parse_key_path(path);
  EXPECT_TRUE(p) << path;
  EXPECT_EQ(set_key(root, *p, YAML::Load(value_yaml)), "") << path;
  return canonical_text(canonical(root));
}

TEST(KeyPath, ParsesNamesAndIndices) {
  const auto p = parse_key_path("cameras[1].distortion.k1");
  ASSERT_TRUE(p);
  ASSERT_EQ(p->steps.size(), 4u);
  EXPECT_EQ(p->steps[0].name, "cameras");
  EXPECT_EQ(p->steps[1].index, 1);
  EXPECT_EQ(p->steps[2].name, "distortion");
  EXPECT_EQ(p->steps[3].name, "k1");
  const auto q = parse_key_path("cameras[0].bump.translate_mm[2]");
  ASSERT_TRUE(q);
  EXPECT_EQ(q->steps.back().index, 2);
  for (const char* bad : {"", ".a", "a.", "a..b", "[0]", "a[x]", "a[-1]", "a b", "a[0]b", "a.[0]"})
    EXPECT_FALSE(parse_key_path(bad)) << bad;
}

TEST(KeyPath, StartsWithWholeSteps) {
  const auto p = *parse_key_path("cameras[0].distortion.k1");
  EXPECT_TRUE(p.starts_with("cameras[0].distortion"));
  EXPECT_TRUE(p.starts_with("cameras"));
  EXPECT_TRUE(p.starts_with("cameras[0].distortion.k1"));
  EXPECT_FALSE(p.starts_with("cameras[0].dist"));
  EXPECT_FALSE(p.starts_with("camera"));
}

TEST(KeyPath, SetsAnElementAsTheHandEditedFileSays) {
  std::string by_hand = kBase;
  by_hand.replace(by_hand.find("[510, -240, 135]"), 16, "[510, -240, 150.5]");
  EXPECT_EQ(edited("trajectory.approach_mm[2]", "150.5"), canonical_text(by_hand));
}

TEST(KeyPath, SetsAWholeListAndAKeyInsideAListItem) {
  std::string by_hand = kBase;
  by_hand.replace(by_hand.find("[510, -240, 135]"), 16, "[500, -200, 140]");
  EXPECT_EQ(edited("trajectory.approach_mm", "[500, -200, 140]"), canonical_text(by_hand));
  std::string fovy = kBase;
  fovy.replace(fovy.find("[4, 5, 6], fovy_deg: 18"), 23, "[4, 5, 6], fovy_deg: 25");
  EXPECT_EQ(edited("cameras[1].fovy_deg", "25"), canonical_text(fovy));
}

TEST(KeyPath, CreatesTheMapsOfAMissingKeyAndLeavesTheRest) {
  std::string by_hand = kBase;
  by_hand.replace(by_hand.find("{name: a, position_mm: [1, 2, 3], fovy_deg: 18}"), 46,
                  "{name: a, position_mm: [1, 2, 3], fovy_deg: 18, distortion: {k1: -0.2}}");
  EXPECT_EQ(edited("cameras[0].distortion.k1", "-0.2"), canonical_text(by_hand));
  std::string method = std::string(kBase) + "method: {name: refine}\n";
  EXPECT_EQ(edited("method", "{name: refine}"), canonical_text(method));
}

TEST(KeyPath, SaysWhyAPathCannotBeSet) {
  YAML::Node root = YAML::Load(kBase);
  const std::string before = canonical(root);
  EXPECT_NE(set_key(root, *parse_key_path("cameras[2].fovy_deg"), YAML::Load("1"))
                .find("cameras[2]: the list cameras has 2 items"),
            std::string::npos);
  EXPECT_NE(set_key(root, *parse_key_path("trajectory.approach_mm.x"), YAML::Load("1"))
                .find("trajectory.approach_mm: not a map"),
            std::string::npos);
  EXPECT_NE(set_key(root, *parse_key_path("trajectory[0]"), YAML::Load("1")).find("not a list"),
            std::string::npos);
  EXPECT_EQ(canonical(root), before);  // nothing changed by a refused edit
}

}  // namespace
}  // namespace sm7::app
