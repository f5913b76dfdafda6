# app/cli/: the sm7sim program: main, the CLI11 registration (one file per command family) and the
# commands that are not a folder's own (run, paper, render, export-scene, fit-camera). Built as a
# library (for the tests) and the program from main.cpp.
sm7_add_library(sm7_cli FOLDER app/cli EXCLUDE main.cpp
                DEPENDS sm7_bench sm7_dataset sm7_sweep sm7_report sm7_rig sm7_scenario sm7_infra
                LIBS CLI11::CLI11)
# The source commit (build_info.hpp), looked up at every build; the file changes only with the commit,
# and only the program compiles it.
set(SM7_BUILD_INFO ${PROJECT_BINARY_DIR}/generated/app/cli/build_info.cpp)
add_custom_target(sm7_build_info
                  COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -DOUT=${SM7_BUILD_INFO} -P
                          ${PROJECT_SOURCE_DIR}/cmake/build_info.cmake
                  BYPRODUCTS ${SM7_BUILD_INFO}
                  COMMENT "source commit" VERBATIM)
add_executable(sm7sim main.cpp ${SM7_BUILD_INFO})
add_dependencies(sm7sim sm7_build_info)
target_link_libraries(sm7sim PRIVATE sm7_cli)
# The CLI is left at build/sm7sim.
set_target_properties(sm7sim PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
install(TARGETS sm7sim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
