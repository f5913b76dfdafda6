# One folder, one library, and the folders' arrows enforced by the build.
#
# sm7_add_library(<target> FOLDER <dir> [DEPENDS <sm7 targets>...] [LIBS <other libraries>...]
#                 [EXCLUDE <files of dir>...] [PACKAGE <name>])
#   A static library of <dir>/*.cpp (less EXCLUDE) whose link dependencies are exactly the arrows
#   from <dir> to other folders (DEPENDS) plus third-party libraries (LIBS). Its users include
#   "<dir>/<name>.hpp": from the source tree in the build, from include/sm7/ once installed.
#   PACKAGE: installed (the library, and <dir>/*.hpp as include/sm7/<dir>/) and exported as
#   sm7::<name> in the sm7sim CMake package (cmake/Sm7Install.cmake); sm7::<name> also names it in
#   the build.
# sm7_check_layering(<name> FOLDERS <dirs>... [DEPENDS <sm7 targets>...])
#   For executables (tests, benchmarks): the same include rule for the files of <dirs>, as the
#   target <name>_layering, which the executables of those folders depend on.
#
# The rule: a file in a folder may include a project header ("folder/name.hpp") only from its own
# folder or from a folder its target depends on, directly or through those targets' own
# dependencies. Every target gets a build step that checks its files (cmake/check_includes.cmake),
# so an include that runs back up the arrows (vision/ including sim/, rig/ including cli/) stops the
# build with the file, the line and the folders that are allowed.

set(SM7_LAYERING_SCRIPT ${CMAKE_CURRENT_LIST_DIR}/check_includes.cmake)

# The folders a target's files may include from: its own and its dependencies' (transitively).
function(_sm7_allowed_folders out own)
  set(allowed ${own})
  foreach(dep ${ARGN})
    get_property(dep_allowed TARGET ${dep} PROPERTY SM7_ALLOWED_FOLDERS)
    if(NOT dep_allowed)
      message(FATAL_ERROR "sm7 layering: ${dep} is not an sm7 library (declare it before its users)")
    endif()
    list(APPEND allowed ${dep_allowed})
  endforeach()
  list(REMOVE_DUPLICATES allowed)
  set(${out} ${allowed} PARENT_SCOPE)
endfunction()

function(_sm7_add_include_check target allowed)
  set(files)
  foreach(folder ${ARGN})
    file(GLOB folder_files CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/${folder}/*.cpp
         ${PROJECT_SOURCE_DIR}/${folder}/*.hpp)
    list(APPEND files ${folder_files})
  endforeach()
  set(stamp ${CMAKE_CURRENT_BINARY_DIR}/${target}.layering)
  string(REPLACE ";" "," allowed_arg "${allowed}")
  string(REPLACE ";" "," files_arg "${files}")
  add_custom_command(
    OUTPUT ${stamp}
    COMMAND ${CMAKE_COMMAND} -DTARGET=${target} -DALLOWED=${allowed_arg} -DFILES=${files_arg}
            -DROOT=${PROJECT_SOURCE_DIR} -DSTAMP=${stamp} -P ${SM7_LAYERING_SCRIPT}
    DEPENDS ${files} ${SM7_LAYERING_SCRIPT}
    COMMENT "Checking the includes of ${target} against its folders' arrows"
    VERBATIM)
  add_custom_target(${target}_layering DEPENDS ${stamp})
endfunction()

function(sm7_add_library target)
  cmake_parse_arguments(A "" "FOLDER;PACKAGE" "DEPENDS;LIBS;EXCLUDE" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/${A_FOLDER}/*.cpp)
  foreach(excluded ${A_EXCLUDE})
    list(REMOVE_ITEM sources ${PROJECT_SOURCE_DIR}/${A_FOLDER}/${excluded})
  endforeach()
  if(sources)
    add_library(${target} STATIC ${sources})
    set(scope PUBLIC)
  else()
    add_library(${target} INTERFACE)
    set(scope INTERFACE)
  endif()
  target_include_directories(${target} ${scope} $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                                                $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/sm7>)
  target_link_libraries(${target} ${scope} ${A_DEPENDS} ${A_LIBS})
  target_compile_features(${target} ${scope} cxx_std_20)  # the headers' language, for their users
  if(A_PACKAGE)
    sm7_install_library(${target} ${A_PACKAGE} ${A_FOLDER})
  endif()
  _sm7_allowed_folders(allowed ${A_FOLDER} ${A_DEPENDS})
  set_property(TARGET ${target} PROPERTY SM7_ALLOWED_FOLDERS ${allowed})
  _sm7_add_include_check(${target} "${allowed}" ${A_FOLDER})
  add_dependencies(${target} ${target}_layering)
endfunction()

function(sm7_check_layering target)
  cmake_parse_arguments(A "" "" "FOLDERS;DEPENDS" ${ARGN})
  _sm7_allowed_folders(allowed "${A_FOLDERS}" ${A_DEPENDS})
  _sm7_add_include_check(${target} "${allowed}" ${A_FOLDERS})
endfunction()
