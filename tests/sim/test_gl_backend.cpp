// Choosing the GL back end (sim/gl_backend.hpp) without rendering: the names, MUJOCO_GL, --gl's
// selection over it, and the message for an unknown name.
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "sim/gl_backend.hpp"

namespace sm7::sim {
namespace {

TEST(GlBackend, NamesParseBackAndNothingElseParses) {
  for (const GlBackend b : {GlBackend::kOsmesa, GlBackend::kEgl})
    EXPECT_EQ(parse_gl_backend(gl_backend_name(b)), b);
  EXPECT_EQ(gl_backend_name(GlBackend::kOsmesa), std::string("osmesa"));
  EXPECT_EQ(gl_backend_name(GlBackend::kEgl), std::string("egl"));
  for (const char* other : {"", "glfw", "EGL", "osmesa ", "vulkan"})
    EXPECT_FALSE(parse_gl_backend(other).has_value()) << other;
}

// One test, in order: the process-wide choice is state (nothing here loads a library).
TEST(GlBackend, MujocoGlChoosesUnlessSelectedAndAnUnknownValueIsRefusedByName) {
  unsetenv(kGlBackendVariable);
  EXPECT_EQ(current_gl_backend(), GlBackend::kOsmesa);  // the default
  setenv(kGlBackendVariable, "", 1);
  EXPECT_EQ(current_gl_backend(), GlBackend::kOsmesa);
  setenv(kGlBackendVariable, "egl", 1);
  EXPECT_EQ(current_gl_backend(), GlBackend::kEgl);
  setenv(kGlBackendVariable, "glfw", 1);
  try {
    current_gl_backend();
    ADD_FAILURE() << "MUJOCO_GL=glfw was accepted";
  } catch (const GlBackendError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("MUJOCO_GL"), std::string::npos) << what;
    EXPECT_NE(what.find("'glfw'"), std::string::npos) << what;
    EXPECT_NE(what.find("'osmesa'"), std::string::npos) << what;
    EXPECT_NE(what.find("'egl'"), std::string::npos) << what;
  }
  select_gl_backend(GlBackend::kOsmesa);  // --gl wins over the variable
  EXPECT_EQ(current_gl_backend(), GlBackend::kOsmesa);
  select_gl_backend(GlBackend::kEgl);  // nothing loaded yet: the choice may still change
  EXPECT_EQ(current_gl_backend(), GlBackend::kEgl);
  unsetenv(kGlBackendVariable);
}

}  // namespace
}  // namespace sm7::sim
