# app/infra/: process and file plumbing that knows nothing of robots: errors and exit codes, the
# worker process pool, running other programs, progress lines, staged output, JSON and PNG helpers,
# stage timers, statistics.
configure_file(version.hpp.in ${PROJECT_BINARY_DIR}/generated/app/infra/version.hpp @ONLY)
sm7_add_library(sm7_infra FOLDER app/infra DEPENDS sm7_core
                LIBS Eigen3::Eigen nlohmann_json::nlohmann_json opencv_core opencv_imgcodecs
                PACKAGE infra)
target_include_directories(sm7_infra PUBLIC $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated>)
# The source commit (build_info.hpp), looked up at every build; the file changes only with the commit.
set(SM7_BUILD_INFO ${PROJECT_BINARY_DIR}/generated/app/infra/build_info.cpp)
add_custom_target(sm7_build_info
                  COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -DOUT=${SM7_BUILD_INFO} -P
                          ${PROJECT_SOURCE_DIR}/cmake/build_info.cmake
                  BYPRODUCTS ${SM7_BUILD_INFO}
                  COMMENT "source commit" VERBATIM)
target_sources(sm7_infra PRIVATE ${SM7_BUILD_INFO})
add_dependencies(sm7_infra sm7_build_info)
install(FILES ${PROJECT_BINARY_DIR}/generated/app/infra/version.hpp
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/sm7/app/infra)
