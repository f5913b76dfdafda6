cmake_minimum_required(VERSION 3.25)
project(sm7sim VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

option(SM7_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SM7_BUILD_TESTS "Build the GoogleTest suite" ON)
option(SM7_BUILD_BENCH "Build the Google Benchmark suite" ON)
option(SM7_BUILD_PYTHON "Build the Python module sm7 (python/)" ON)
option(SM7_BUILD_FUZZ "Build the libFuzzer targets of the file loaders (fuzz/; clang, SM7_SANITIZE)" OFF)

add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
if(SM7_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(SM7_BUILD_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang" OR NOT SM7_SANITIZE)
    message(FATAL_ERROR "SM7_BUILD_FUZZ needs clang and SM7_SANITIZE=ON (the `fuzz` preset)")
  endif()
  # Coverage feedback for libFuzzer in every library; the fuzz executables add the fuzzer itself.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

include(GNUInstallDirs)
# Static libraries that also go into the Python module (python/) and into users' shared objects.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

# Every dependency is a Debian 12 package (scripts/setup.sh installs them); nothing is downloaded.
# The libraries' own are found in one file, which the installed package's config uses too.
include(cmake/sm7simDependencies.cmake)
find_package(CLI11 REQUIRED)

# The data folder (models/, scenes/) is found at run time (core/data_dir.hpp): beside an installed
# program, or through this file in a build tree, which names the source tree; nothing compiled
# names it.
file(CONFIGURE OUTPUT ${PROJECT_BINARY_DIR}/sm7sim-source-dir.txt CONTENT "${PROJECT_SOURCE_DIR}\n")

# The folders are the architecture (docs/architecture.md): one library each, declared in the order
# of the arrows between them, which the build enforces (cmake/Sm7Layering.cmake).
include(cmake/Sm7Install.cmake)
include(cmake/Sm7Layering.cmake)
add_subdirectory(core)
add_subdirectory(vision)
add_subdirectory(controller)
add_subdirectory(sim)
add_subdirectory(app)
add_subdirectory(bench)
if(SM7_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()
if(SM7_BUILD_PYTHON)
  add_subdirectory(python)
endif()

# Install rules, the CMake and pkg-config packages (cmake/Sm7Install.cmake) and the Debian package
# (cmake/Sm7Packaging.cmake: `cpack -G DEB` in build/).
sm7_install_package()
include(cmake/Sm7Packaging.cmake)

if(SM7_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()
