// The plug-in interface's version follows its headers: controller/estimation_method.hpp and
// controller/method_registry.hpp are fingerprinted (FNV-1a of their bytes) beside the version they
// describe, so a change to either fails here until someone decides: if it changes a type a plug-in
// sees (layout or meaning), bump SM7_METHOD_API_VERSION (controller/method_plugin.hpp); either way,
// record the new fingerprint below. A loaded library of another version is refused (test_plugin_cli).
#include <gtest/gtest.h>

#include <string>

#include "app/plugin/plugin_loader.hpp"
#include "controller/method_plugin.hpp"
#include "support_cli.hpp"

namespace sm7::app {
namespace {

TEST(PluginApiVersion, TheInterfacesHeadersAreTheOnesVersionTwoDescribes) {
  const std::string root = SM7_SOURCE_DIR;
  const std::string headers = testing::read_text(root + "/controller/estimation_method.hpp") +
                              testing::read_text(root + "/controller/method_registry.hpp");
  EXPECT_EQ(SM7_METHOD_API_VERSION, 2);
  EXPECT_EQ(fnv1a64_hash(headers), "fnv1a64:fab38bd1c9c14527")
      << "the method interface's headers changed: bump SM7_METHOD_API_VERSION if a type a plug-in "
         "sees changed, and record the new fingerprint here";
}

// The fingerprint itself: FNV-1a's published test vectors (64 bits).
TEST(PluginApiVersion, TheFingerprintIsFnv1a64) {
  EXPECT_EQ(fnv1a64_hash(""), "fnv1a64:cbf29ce484222325");
  EXPECT_EQ(fnv1a64_hash("a"), "fnv1a64:af63dc4c8601ec8c");
  EXPECT_EQ(fnv1a64_hash("foobar"), "fnv1a64:85944171f73967e8");
}

}  // namespace
}  // namespace sm7::app
