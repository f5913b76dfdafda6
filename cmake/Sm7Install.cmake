# What `cmake --install` puts under the prefix (and the Debian package under /usr):
#
#   bin/sm7sim, bin/sm7bench                the programs
#   lib/libsm7_<name>.a                     the libraries sm7_add_library(... PACKAGE <name>) declares
#   include/sm7/<folder>/*.hpp              their headers, included as in the tree: "vision/camera_model.hpp"
#   lib/cmake/sm7sim/                       the CMake package: find_package(sm7sim CONFIG), sm7::<name>
#   lib/pkgconfig/sm7sim.pc                 the same libraries for pkg-config
#   lib/python3/dist-packages/sm7/          the Python package sm7 (python/sm7/ and its extension)
#   share/sm7sim/models, share/sm7sim/scenes, share/sm7sim/python (the figure scripts): the data
#                                            the programs find beside themselves
#                                           (core/data_dir.hpp)
#   share/doc/sm7sim/                       README.md, LICENSE, NOTICE
#
# Nothing installed names the source or build tree: the package's files use paths relative to the
# prefix, and the third-party libraries are found again on the user's machine
# (cmake/sm7simDependencies.cmake).
include(CMakePackageConfigHelpers)

set(SM7_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/sm7sim)
set(SM7_INSTALL_DATADIR ${CMAKE_INSTALL_DATADIR}/sm7sim)
set(SM7_INSTALL_PYTHONDIR lib/python3/dist-packages
    CACHE STRING "Where the Python module sm7 is installed, relative to the prefix")

# Installs library `target` and its folder's headers, exported as sm7::<name> (Sm7Layering.cmake).
function(sm7_install_library target name folder)
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${name})
  add_library(sm7::${name} ALIAS ${target})
  install(TARGETS ${target} EXPORT sm7simTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  file(GLOB headers CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/${folder}/*.hpp)
  install(FILES ${headers} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/sm7/${folder})
  set_property(GLOBAL APPEND PROPERTY SM7_PACKAGE_LIBRARIES ${target})
endfunction()

# The package files, the data and the documents; called once, after every library is declared.
function(sm7_install_package)
  install(EXPORT sm7simTargets NAMESPACE sm7:: DESTINATION ${SM7_INSTALL_CMAKEDIR})
  configure_package_config_file(
    ${PROJECT_SOURCE_DIR}/cmake/sm7simConfig.cmake.in ${PROJECT_BINARY_DIR}/sm7simConfig.cmake
    INSTALL_DESTINATION ${SM7_INSTALL_CMAKEDIR} PATH_VARS SM7_INSTALL_DATADIR)
  write_basic_package_version_file(${PROJECT_BINARY_DIR}/sm7simConfigVersion.cmake
                                   COMPATIBILITY SameMinorVersion)
  install(FILES ${PROJECT_BINARY_DIR}/sm7simConfig.cmake
                ${PROJECT_BINARY_DIR}/sm7simConfigVersion.cmake
                ${PROJECT_SOURCE_DIR}/cmake/sm7simDependencies.cmake
          DESTINATION ${SM7_INSTALL_CMAKEDIR})

  # pkg-config: the libraries in link order (users before what they use), then the third-party
  # libraries that have no .pc file of their own on Debian 12. Relative to the .pc file's folder.
  get_property(libraries GLOBAL PROPERTY SM7_PACKAGE_LIBRARIES)
  list(REVERSE libraries)
  set(SM7_PC_LIBS "")
  foreach(library ${libraries})
    string(APPEND SM7_PC_LIBS " -l${library}")
  endforeach()
  file(RELATIVE_PATH SM7_PC_PREFIX /prefix/${CMAKE_INSTALL_LIBDIR}/pkgconfig /prefix)
  string(REGEX REPLACE "/$" "" SM7_PC_PREFIX "${SM7_PC_PREFIX}")
  configure_file(${PROJECT_SOURCE_DIR}/cmake/sm7sim.pc.in ${PROJECT_BINARY_DIR}/sm7sim.pc @ONLY)
  install(FILES ${PROJECT_BINARY_DIR}/sm7sim.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

  install(DIRECTORY ${PROJECT_SOURCE_DIR}/models ${PROJECT_SOURCE_DIR}/scenes
          DESTINATION ${SM7_INSTALL_DATADIR})
  # The figure scripts, found by the programs in python/ of the data folder.
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/python/sm7_figures DESTINATION ${SM7_INSTALL_DATADIR}/python
          PATTERN "__pycache__" EXCLUDE)
  # README.md beside docs/, so that its links (docs/*.md) lead somewhere in the installed tree too.
  install(FILES ${PROJECT_SOURCE_DIR}/README.md ${PROJECT_SOURCE_DIR}/LICENSE
                ${PROJECT_SOURCE_DIR}/NOTICE DESTINATION ${CMAKE_INSTALL_DOCDIR})
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/docs DESTINATION ${CMAKE_INSTALL_DOCDIR})
endfunction()
