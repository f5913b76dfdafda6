// write_bop and a distorted camera whose sample holds no rectified view (one made without it): a
// clear refusal naming the sample's labels.json, the camera and what was expected, before anything
// of bop/ is written.
#include <gtest/gtest.h>

#include <filesystem>

#include <nlohmann/json.hpp>

#include "app/dataset/bop.hpp"
#include "app/infra/errors.hpp"
#include "support_cli.hpp"

namespace sm7::app {
namespace {

using Json = nlohmann::ordered_json;

TEST(BopRectified, RefusesADistortedCameraWithoutItsRectifiedView) {
  const testing::ScratchDir dir("bop-rectified");
  Json cam = {{"name", "cam_left"},
              {"distortion", {{"k1", -0.25}, {"k2", 0.0}, {"p1", 0.0}, {"p2", 0.0}, {"k3", 0.0}}}};
  const std::vector<Json> labels{{{"index", 3}, {"cameras", Json::array({cam})}}};
  try {
    write_bop(dir.path(), labels);
    ADD_FAILURE() << "expected a UserError";
  } catch (const UserError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find((dir.path() / "samples" / "000003" / "labels.json").string()),
              std::string::npos)
        << m;
    EXPECT_NE(m.find("camera 'cam_left' is distorted"), std::string::npos) << m;
    EXPECT_NE(m.find("expected a `rectified` block"), std::string::npos) << m;
  }
  EXPECT_FALSE(std::filesystem::exists(dir.path() / kBopDir));
}

}  // namespace
}  // namespace sm7::app
