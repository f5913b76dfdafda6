# app/infra/: process and file plumbing that knows nothing of robots: errors and exit codes, the
# worker process pool, running other programs, progress lines, staged output, JSON and PNG helpers,
# stage timers, statistics.
configure_file(version.hpp.in ${PROJECT_BINARY_DIR}/generated/app/infra/version.hpp @ONLY)
sm7_add_library(sm7_infra FOLDER app/infra DEPENDS sm7_core
                LIBS Eigen3::Eigen nlohmann_json::nlohmann_json opencv_core opencv_imgcodecs
                PACKAGE infra)
target_include_directories(sm7_infra PUBLIC $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated>)
install(FILES ${PROJECT_BINARY_DIR}/generated/app/infra/version.hpp
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/sm7/app/infra)
