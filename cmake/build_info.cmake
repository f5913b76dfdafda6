# Writes OUT, the source commit the build was made from, at every build (app/cli/CMakeLists.txt):
# `git rev-parse HEAD` of ROOT, with "-modified" when tracked files differ from it, or "unknown"
# outside a git checkout. The file is rewritten only when its text changes, so a build with the same
# commit recompiles nothing and a new commit recompiles this one file.
execute_process(COMMAND git -C ${ROOT} rev-parse HEAD OUTPUT_VARIABLE commit
                RESULT_VARIABLE failed OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(failed OR NOT commit)
  set(commit unknown)
else()
  execute_process(COMMAND git -C ${ROOT} status --porcelain --untracked-files=no
                  OUTPUT_VARIABLE changes RESULT_VARIABLE status_failed ERROR_QUIET)
  if(NOT status_failed AND changes)
    string(APPEND commit -modified)
  endif()
endif()
string(CONFIGURE [=[
// Generated at build time by cmake/build_info.cmake; not in the source tree.
#include "app/cli/build_info.hpp"
namespace sm7::app {
const char* source_commit() { return "@commit@"; }
}  // namespace sm7::app
]=] text @ONLY)
if(EXISTS ${OUT})
  file(READ ${OUT} old)
endif()
if(NOT old STREQUAL text)
  file(WRITE ${OUT} "${text}")
endif()
