# A user's project built against the installed sm7sim, out of the source tree
# (tests/package/run_package_test.cmake installs it into a scratch prefix and builds this with
# CMAKE_PREFIX_PATH set to it): the CMake package and the pkg-config file, each used as documented
# in docs/install.md.
cmake_minimum_required(VERSION 3.25)
project(sm7sim_consumer LANGUAGES CXX)

find_package(sm7sim 0.1 CONFIG REQUIRED)
foreach(name core vision controller sim infra scenario rig report)
  if(NOT TARGET sm7::${name})
    message(FATAL_ERROR "find_package(sm7sim) did not define sm7::${name}")
  endif()
endforeach()

# sm7::vision: a known camera recovered from exact projections.
add_executable(fit_known_camera fit_known_camera.cpp)
target_link_libraries(fit_known_camera PRIVATE sm7::vision)

# sm7::sim (through sm7::rig, which builds a scenario's scene): one frame with the tool's tag in it,
# from the installed scene and model.
add_executable(render_one_frame render_one_frame.cpp)
target_link_libraries(render_one_frame PRIVATE sm7::rig)
target_compile_definitions(render_one_frame PRIVATE SM7SIM_DATA_DIR="${sm7sim_DATA_DIR}")

# The same fit through pkg-config's sm7sim.pc.
find_package(PkgConfig REQUIRED)
pkg_check_modules(SM7SIM_PC REQUIRED IMPORTED_TARGET sm7sim)
add_executable(fit_known_camera_pkgconfig fit_known_camera.cpp)
target_link_libraries(fit_known_camera_pkgconfig PRIVATE PkgConfig::SM7SIM_PC)  # -std=c++20 from sm7sim.pc
