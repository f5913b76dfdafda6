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

// A tree's content as text, whatever the style it is written in (flow or block).
std::string structure(const YAML::Node& n) {
  if (n.IsScalar()) return "'" + n.Scalar() + "'";
  std::string out;
  if (n.IsSequence()) {
    for (const auto& item : n) out += (out.empty() ? "" : ", ") + structure(item);
    return "[" + out + "]";
  }
  if (n.IsMap()) {
    for (const auto& e : n)
      out += (out.empty() ? "" : ", ") + e.first.Scalar() + ": " + structure(e.second);
    return "{" + out + "}";
  }
  return "~";
}
std::string canonical_text(const std::string& text) {
  return structure(YAML::Load(text));
}
// `text` with its one occurrence of `from` replaced by `to`.
std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}
std::string edited(const std::string& path, const std::string& value_yaml) {
  YAML::Node root = YAML::Load(kBase);
  const auto p = parse_key_path(path);
  EXPECT_TRUE(p) << path;
  EXPECT_EQ(set_key(root, *p, YAML::Load(value_yaml)), "") << path;
  return structure(root);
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
  EXPECT_EQ(edited("trajectory.approach_mm[2]", "150.5"),
            canonical_text(replaced(kBase, "[510, -240, 135]", "[510, -240, 150.5]")));
  // The comparison sees a change: the unedited file is another tree.
  EXPECT_NE(edited("trajectory.approach_mm[2]", "150.5"), canonical_text(kBase));
}

TEST(KeyPath, SetsAWholeListAndAKeyInsideAListItem) {
  EXPECT_EQ(edited("trajectory.approach_mm", "[500, -200, 140]"),
            canonical_text(replaced(kBase, "[510, -240, 135]", "[500, -200, 140]")));
  EXPECT_EQ(edited("cameras[1].fovy_deg", "25"),
            canonical_text(replaced(kBase, "[4, 5, 6], fovy_deg: 18", "[4, 5, 6], fovy_deg: 25")));
}

TEST(KeyPath, CreatesTheMapsOfAMissingKeyAndLeavesTheRest) {
  EXPECT_EQ(edited("cameras[0].distortion.k1", "-0.2"),
            canonical_text(replaced(kBase, "[1, 2, 3], fovy_deg: 18}",
                                    "[1, 2, 3], fovy_deg: 18, distortion: {k1: -0.2}}")));
  EXPECT_EQ(edited("method", "{name: refine}"),
            canonical_text(std::string(kBase) + "method: {name: refine}\n"));
}

TEST(KeyPath, SaysWhyAPathCannotBeSet) {
  YAML::Node root = YAML::Load(kBase);
  const std::string before = structure(root);
  EXPECT_NE(set_key(root, *parse_key_path("cameras[2].fovy_deg"), YAML::Load("1"))
                .find("cameras[2]: the list cameras has 2 items"),
            std::string::npos);
  EXPECT_NE(set_key(root, *parse_key_path("trajectory.approach_mm.x"), YAML::Load("1"))
                .find("trajectory.approach_mm: not a map"),
            std::string::npos);
  EXPECT_NE(set_key(root, *parse_key_path("trajectory[0]"), YAML::Load("1")).find("not a list"),
            std::string::npos);
  EXPECT_EQ(structure(root), before);  // nothing changed by a refused edit
}

TEST(KeyPath, OneKeyInTwoSpellingsIsOneKey) {
  const KeyPath a = *parse_key_path("cameras[2].fovy_deg"),
                b = *parse_key_path("cameras[002].fovy_deg");
  EXPECT_EQ(a.canonical(), "cameras[2].fovy_deg");
  EXPECT_EQ(b.canonical(), "cameras[2].fovy_deg");
  EXPECT_EQ(b.text, "cameras[002].fovy_deg");  // as written, for the files' columns
  EXPECT_TRUE(b.starts_with("cameras[2]"));
  EXPECT_TRUE(a.starts_with(*parse_key_path("cameras[02]")));
  EXPECT_FALSE(a.starts_with("cameras[20]"));
  EXPECT_FALSE(a.starts_with("cameras[2].fovy"));  // a step, not a prefix of its text
  EXPECT_FALSE(parse_key_path("cameras[2]")->starts_with(a));
}

TEST(KeyPath, LabelSaysTheKeyInWordsWithItsUnit) {
  const auto label = [](const char* key) { return key_label(*parse_key_path(key)); };
  EXPECT_EQ(label("trajectory.approach_mm[2]"), "trajectory approach z, mm");
  EXPECT_EQ(label("cameras[0].pose.yaw_deg"), "camera 0 pose yaw, deg");
  EXPECT_EQ(label("cameras[1].bump.translate_mm[01]"), "camera 1 bump translate y, mm");
  EXPECT_EQ(label("cameras[0].distortion.k1"), "camera 0 distortion k1");
  EXPECT_EQ(label("cameras.count"), "number of cameras");
  EXPECT_EQ(label("cameras.distance_mm"), "camera distance, mm");
  EXPECT_EQ(label("trajectory.approach_mm"), "trajectory approach, mm");
  EXPECT_EQ(label("method"), "method");
  EXPECT_EQ(key_unit(*parse_key_path("cameras[0].known.focal_px")), "px");
  EXPECT_EQ(key_unit(*parse_key_path("obstacles")), "");
}

}  // namespace
}  // namespace sm7::app
