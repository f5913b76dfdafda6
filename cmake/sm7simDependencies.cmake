# The third-party libraries the sm7 libraries link, found the same way for the build (CMakeLists.txt
# includes this file) and for the users of the installed package (sm7simConfig.cmake includes the
# installed copy with SM7_FIND_FOR_PACKAGE set: then a missing library makes find_package(sm7sim)
# report "not found" instead of stopping). Every one is a Debian 12 package (scripts/setup.sh lists
# them); nothing is downloaded.
include(CMakeFindDependencyMacro)

macro(_sm7_find_package)
  if(SM7_FIND_FOR_PACKAGE)
    find_dependency(${ARGV})
  else()
    find_package(${ARGV} REQUIRED)
  endif()
endmacro()

# Stops: a fatal error in the build, a package not found for find_package(sm7sim).
macro(_sm7_missing what)
  if(SM7_FIND_FOR_PACKAGE)
    set(sm7sim_NOT_FOUND_MESSAGE "${what} was not found (scripts/setup.sh lists the Debian packages)")
    set(sm7sim_FOUND FALSE)
    return()
  endif()
  message(FATAL_ERROR "${what} was not found (scripts/setup.sh lists the Debian packages)")
endmacro()

# MuJoCo 2.2.2 (libmujoco-dev). Its CMake package names build-only include folders (libqhull_r) that
# the -dev package does not install, so the library and header are found directly.
if(NOT TARGET mujoco::mujoco)
  find_library(MUJOCO_LIBRARY NAMES mujoco)
  find_path(MUJOCO_INCLUDE_DIR NAMES mujoco/mujoco.h)
  if(NOT MUJOCO_LIBRARY OR NOT MUJOCO_INCLUDE_DIR)
    _sm7_missing("MuJoCo (libmujoco-dev)")
  endif()
  add_library(mujoco::mujoco UNKNOWN IMPORTED)
  set_target_properties(mujoco::mujoco PROPERTIES
    IMPORTED_LOCATION "${MUJOCO_LIBRARY}"
    INTERFACE_INCLUDE_DIRECTORIES "${MUJOCO_INCLUDE_DIR}")
endif()

_sm7_find_package(Eigen3 3.4 NO_MODULE)
# Boost.Math (header-only, libboost-dev): the chi-square quantiles of controller/changepoint_method.cpp.
_sm7_find_package(Boost 1.74 CONFIG)

# OpenCV: only core, imgproc, imgcodecs, videoio (the videos of `run --frames`) and calib3d (lens
# distortion: sim/lens_distortion.hpp) are needed. Their Debian -dev packages ship the libraries and
# headers but not OpenCVConfig.cmake (that comes with the 100-package libopencv-dev), so they are found
# directly.
find_path(OPENCV_INCLUDE_DIR NAMES opencv2/core.hpp PATH_SUFFIXES opencv4)
if(NOT OPENCV_INCLUDE_DIR)
  _sm7_missing("OpenCV's headers (libopencv-core-dev)")
endif()
foreach(component core imgproc imgcodecs videoio calib3d)
  if(NOT TARGET opencv_${component})
    find_library(OPENCV_${component}_LIBRARY NAMES opencv_${component})
    if(NOT OPENCV_${component}_LIBRARY)
      _sm7_missing("opencv_${component} (libopencv-${component}-dev)")
    endif()
    add_library(opencv_${component} UNKNOWN IMPORTED)
    set_target_properties(opencv_${component} PROPERTIES
      IMPORTED_LOCATION "${OPENCV_${component}_LIBRARY}"
      INTERFACE_INCLUDE_DIRECTORIES "${OPENCV_INCLUDE_DIR}")
  endif()
endforeach()

_sm7_find_package(yaml-cpp)
_sm7_find_package(nlohmann_json 3.11)

_sm7_find_package(PkgConfig)
# The GL back ends' libraries (libOSMesa, libEGL) are not linked: sim/gl_backend.cpp opens the chosen
# one at run time, so OSMesa and EGL never share a process.

# libapriltag 3.3: the detector is in libapriltag, the image_u8 helpers in libapriltag-utils.
if(NOT TARGET apriltag::apriltag)
  find_library(APRILTAG_LIBRARY NAMES apriltag)
  find_library(APRILTAG_UTILS_LIBRARY NAMES apriltag-utils libapriltag-utils.so.3)
  find_path(APRILTAG_INCLUDE_DIR NAMES apriltag/apriltag.h)
  if(NOT APRILTAG_LIBRARY OR NOT APRILTAG_UTILS_LIBRARY OR NOT APRILTAG_INCLUDE_DIR)
    _sm7_missing("libapriltag (libapriltag-dev)")
  endif()
  add_library(apriltag::apriltag UNKNOWN IMPORTED)
  set_target_properties(apriltag::apriltag PROPERTIES
    IMPORTED_LOCATION "${APRILTAG_LIBRARY}"
    INTERFACE_INCLUDE_DIRECTORIES "${APRILTAG_INCLUDE_DIR}"
    INTERFACE_LINK_LIBRARIES "${APRILTAG_UTILS_LIBRARY}")
endif()
