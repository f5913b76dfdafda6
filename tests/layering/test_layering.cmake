# The layering check (cmake/check_includes.cmake) refuses an include that runs back up the arrows
# and accepts one that follows them. Run by ctest: cmake -DROOT=<source tree> -DWORK=<scratch>
# -P test_layering.cmake; fails (a CMake error) when the check does not behave.
set(script ${ROOT}/cmake/check_includes.cmake)
file(MAKE_DIRECTORY ${WORK})
set(source ${WORK}/vision_file.cpp)
file(WRITE ${source} "#include <vector>\n#include \"core/gray_image.hpp\"\n#include \"sim/world.hpp\"\n")

# vision/ may include core/ but not sim/: the check must fail and name the file and the header.
execute_process(
  COMMAND ${CMAKE_COMMAND} -DTARGET=sm7_vision -DALLOWED=vision,core -DFILES=${source}
          -DROOT=${ROOT} -DSTAMP=${WORK}/refused.stamp -P ${script}
  RESULT_VARIABLE refused ERROR_VARIABLE refused_message)
if(refused EQUAL 0)
  message(FATAL_ERROR "an include of sim/ from vision/ was accepted")
endif()
if(NOT refused_message MATCHES "vision_file.cpp: #include \"sim/world.hpp\"")
  message(FATAL_ERROR "the refusal does not name the file and the header:\n${refused_message}")
endif()
if(EXISTS ${WORK}/refused.stamp)
  message(FATAL_ERROR "a refused check left its stamp (the build would go on)")
endif()

# With sim/ among the allowed folders the same file passes and the stamp is written.
execute_process(
  COMMAND ${CMAKE_COMMAND} -DTARGET=sm7_sim_user -DALLOWED=vision,core,sim -DFILES=${source}
          -DROOT=${ROOT} -DSTAMP=${WORK}/accepted.stamp -P ${script}
  RESULT_VARIABLE accepted ERROR_VARIABLE accepted_message)
if(NOT accepted EQUAL 0 OR NOT EXISTS ${WORK}/accepted.stamp)
  message(FATAL_ERROR "an allowed include was refused:\n${accepted_message}")
endif()
file(REMOVE_RECURSE ${WORK})
