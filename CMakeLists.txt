cmake_minimum_required(VERSION 3.25)
project(sm7sim VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

option(SM7_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SM7_BUILD_TESTS "Build the GoogleTest suite" ON)
option(SM7_BUILD_BENCH "Build the Google Benchmark suite" ON)

add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
if(SM7_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# Every dependency is a Debian 12 package (scripts/setup.sh installs them); nothing is downloaded.
# MuJoCo 2.2.2 (libmujoco-dev). Its CMake package names build-only include folders (libqhull_r) that
# the -dev package does not install, so the library and header are found directly.
find_library(MUJOCO_LIBRARY NAMES mujoco REQUIRED)
find_path(MUJOCO_INCLUDE_DIR NAMES mujoco/mujoco.h REQUIRED)
add_library(mujoco::mujoco UNKNOWN IMPORTED)
set_target_properties(mujoco::mujoco PROPERTIES
  IMPORTED_LOCATION "${MUJOCO_LIBRARY}"
  INTERFACE_INCLUDE_DIRECTORIES "${MUJOCO_INCLUDE_DIR}")
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
# OpenCV: only core, imgproc and imgcodecs are needed. Their Debian -dev packages ship the libraries
# and headers but not OpenCVConfig.cmake (that comes with the 100-package libopencv-dev), so they are
# found directly.
find_path(OPENCV_INCLUDE_DIR NAMES opencv2/core.hpp PATH_SUFFIXES opencv4 REQUIRED)
foreach(component core imgproc imgcodecs)
  find_library(OPENCV_${component}_LIBRARY NAMES opencv_${component} REQUIRED)
  add_library(opencv_${component} UNKNOWN IMPORTED)
  set_target_properties(opencv_${component} PROPERTIES
    IMPORTED_LOCATION "${OPENCV_${component}_LIBRARY}"
    INTERFACE_INCLUDE_DIRECTORIES "${OPENCV_INCLUDE_DIR}")
endforeach()
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
# libapriltag 3.3: the detector is in libapriltag, the image_u8 helpers in libapriltag-utils.
find_library(APRILTAG_LIBRARY NAMES apriltag REQUIRED)
find_library(APRILTAG_UTILS_LIBRARY NAMES apriltag-utils libapriltag-utils.so.3 REQUIRED)
find_path(APRILTAG_INCLUDE_DIR NAMES apriltag/apriltag.h REQUIRED)
add_library(apriltag::apriltag UNKNOWN IMPORTED)
set_target_properties(apriltag::apriltag PROPERTIES
  IMPORTED_LOCATION "${APRILTAG_LIBRARY}"
  INTERFACE_INCLUDE_DIRECTORIES "${APRILTAG_INCLUDE_DIR}"
  INTERFACE_LINK_LIBRARIES "${APRILTAG_UTILS_LIBRARY}")

# Where the robot model lives; the binary can be pointed elsewhere with SM7_MODELS_DIR.
set(SM7_MODELS_DIR "${CMAKE_CURRENT_SOURCE_DIR}/models")
# Where the figure scripts live (python/sm7_figures); the binary looks beside itself first
# (../share/sm7sim/python) and can be pointed elsewhere with SM7_PYTHON_DIR
# (app/report/figure_scripts.hpp).
set(SM7_PYTHON_DIR "${CMAKE_CURRENT_SOURCE_DIR}/python")

# The folders are the architecture (docs/architecture.md): one library each, declared in the order
# of the arrows between them, which the build enforces (cmake/Sm7Layering.cmake).
include(cmake/Sm7Layering.cmake)
add_subdirectory(core)
add_subdirectory(vision)
add_subdirectory(controller)
add_subdirectory(sim)
add_subdirectory(app)
add_subdirectory(bench)
add_subdirectory(app/cli)

if(SM7_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()
