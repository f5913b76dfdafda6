# The installed package works without the source or build tree. Run by ctest:
#   cmake -DROOT=<source tree> -DBUILD=<build tree> -DWORK=<scratch> -DLIBDIR=<lib dir>
#         [-DPYTHON=<python3> -DPYTHONDIR=<module dir>] -P test_package.cmake
# `cmake --install` into WORK/prefix; no installed file names the source tree (so none names the
# build tree or the prefix either: the package is relocatable); the installed sm7sim renders a frame
# from its own share/sm7sim, and the installed Python module finds it too; then tests/consumer/, a
# user's project, is configured, built and run against the prefix with find_package(sm7sim) and
# with pkg-config, and render_one_frame.cpp compiled by c++ with pkg-config's flags alone; then
# examples/method_plugin is built against the prefix and run by the installed sm7sim (methods,
# compare). Fails (a CMake error) at the first step that does not; WORK is kept then.
cmake_minimum_required(VERSION 3.25)  # policies of a script: empty list elements kept
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
set(prefix ${WORK}/prefix)
# Nothing may come from the caller's environment: the data is found from where the program is.
set(clean_env ${CMAKE_COMMAND} -E env --unset=SM7_DATA_DIR --unset=SM7_MODELS_DIR)

# Runs a command in WORK; its stdout in last_output. (No ';' in arguments: CMake splits lists there.)
function(run what)
  execute_process(COMMAND ${ARGN} WORKING_DIRECTORY ${WORK} RESULT_VARIABLE rc
                  OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (${rc}):\n${out}\n${err}")
  endif()
  message(STATUS "${what}: ok")
  set(last_output "${out}" PARENT_SCOPE)
endfunction()

run("cmake --install" ${CMAKE_COMMAND} --install ${BUILD} --prefix ${prefix})

file(GLOB_RECURSE installed LIST_DIRECTORIES false ${prefix}/*)
foreach(file ${installed})
  file(STRINGS ${file} lines)
  string(FIND "${lines}" "${ROOT}" at)
  if(NOT at EQUAL -1)
    file(RELATIVE_PATH rel ${prefix} ${file})
    message(FATAL_ERROR "the installed ${rel} names the source tree ${ROOT}")
  endif()
endforeach()
foreach(expected bin/sm7sim share/sm7sim/models/sm7.xml share/sm7sim/scenes/paper/no_obstacle.yaml
                 include/sm7/vision/camera_model.hpp include/sm7/app/infra/version.hpp
                 ${LIBDIR}/cmake/sm7sim/sm7simConfig.cmake ${LIBDIR}/pkgconfig/sm7sim.pc)
  if(NOT EXISTS ${prefix}/${expected})
    message(FATAL_ERROR "the install has no ${expected}")
  endif()
endforeach()

# The installed README's links into docs/ lead to installed files (share/doc/sm7sim/docs/).
file(GLOB_RECURSE installed_readme ${prefix}/share/doc/*/README.md)
if(NOT installed_readme)
  message(FATAL_ERROR "the install has no README.md under share/doc")
endif()
get_filename_component(doc_dir ${installed_readme} DIRECTORY)
file(READ ${installed_readme} readme)
# From "(" on: a "]" at the start of a list element would break the CMake list.
string(REGEX MATCHALL "\\(docs/[^)#]+" links "${readme}")
list(LENGTH links link_count)
if(link_count LESS 5)
  message(FATAL_ERROR "the installed README links to ${link_count} files of docs/, expected its links")
endif()
foreach(link ${links})
  string(SUBSTRING "${link}" 1 -1 target)
  if(NOT EXISTS ${doc_dir}/${target})
    message(FATAL_ERROR "the installed README links to ${target}, which is not installed")
  endif()
endforeach()
message(STATUS "the installed README's ${link_count} links into docs/: ok")

run("installed sm7sim render" ${clean_env} ${prefix}/bin/sm7sim render
    ${prefix}/share/sm7sim/scenes/paper/no_obstacle.yaml --step 0 -o ${WORK}/render)
if(NOT EXISTS ${WORK}/render/frame.json OR NOT EXISTS ${WORK}/render/cam_centre.png)
  message(FATAL_ERROR "the installed sm7sim render wrote no frame.json or cam_centre.png")
endif()

if(PYTHON)
  run("installed Python module" ${clean_env} PYTHONPATH=${prefix}/${PYTHONDIR}
      PYTHONDONTWRITEBYTECODE=1 ${PYTHON} -c "import sm7\nprint(sm7.__file__)\nprint(sm7.data_dir())")
  string(REPLACE "\n" ";" printed "${last_output}")
  list(GET printed 0 module)
  list(GET printed 1 data)
  string(FIND "${module}" "${prefix}/${PYTHONDIR}/sm7" at)
  if(NOT at EQUAL 0 OR NOT data STREQUAL "${prefix}/share/sm7sim")
    message(FATAL_ERROR "the installed module is not the one imported, or it does not find the "
                        "installed share/sm7sim:\n${last_output}")
  endif()
endif()

run("consumer: configure" ${CMAKE_COMMAND} -E env PKG_CONFIG_PATH=${prefix}/${LIBDIR}/pkgconfig
    ${CMAKE_COMMAND} -S ${ROOT}/tests/consumer -B ${WORK}/consumer -DCMAKE_BUILD_TYPE=Release
    -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_FIND_PACKAGE_NO_PACKAGE_REGISTRY=ON)
run("consumer: build" ${CMAKE_COMMAND} --build ${WORK}/consumer -j 2)
foreach(program fit_known_camera fit_known_camera_pkgconfig render_one_frame)
  run("consumer: ${program}" ${clean_env} ${WORK}/consumer/${program})
  message(STATUS "  ${last_output}")
endforeach()

# The pkg-config route on its own, as a Makefile user takes it: the compiler is given nothing but
# what `pkg-config --cflags --libs sm7sim` prints (the C++ standard included), no CMake around it.
run("pkg-config --cflags --libs sm7sim" ${CMAKE_COMMAND} -E env
    PKG_CONFIG_PATH=${prefix}/${LIBDIR}/pkgconfig pkg-config --cflags --libs sm7sim)
string(STRIP "${last_output}" pc_flags)
separate_arguments(pc_flags UNIX_COMMAND "${pc_flags}")
run("consumer: c++ with pkg-config's flags alone" c++ -O1 -o ${WORK}/render_one_frame_pc
    -DSM7SIM_DATA_DIR="${prefix}/share/sm7sim" ${ROOT}/tests/consumer/render_one_frame.cpp ${pc_flags})
run("consumer: render_one_frame_pc" ${clean_env} ${WORK}/render_one_frame_pc)
message(STATUS "  ${last_output}")

# examples/method_plugin, built against the installed package alone (sm7::method_sdk), loaded by the
# installed sm7sim: `methods --plugin` lists its methods with the library as their source, and
# `compare` runs them beside `paper` twice: every method places every trial, the same numbers both
# times.
run("method plug-in: configure" ${CMAKE_COMMAND} -S ${ROOT}/examples/method_plugin
    -B ${WORK}/method_plugin -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH=${prefix}
    -DCMAKE_FIND_PACKAGE_NO_PACKAGE_REGISTRY=ON)
run("method plug-in: build" ${CMAKE_COMMAND} --build ${WORK}/method_plugin -j 2)
file(REAL_PATH ${WORK}/method_plugin/libmylab_methods.so plugin_lib)
run("installed sm7sim methods --plugin" ${clean_env} ${prefix}/bin/sm7sim methods --plugin
    ${plugin_lib})
foreach(method mylab_recency mylab_paper)
  string(FIND "${last_output}" "\n${method} (${plugin_lib}): " at)
  if(at EQUAL -1)
    message(FATAL_ERROR "sm7sim methods --plugin lists no line '${method} (${plugin_lib}): ...':\n"
                        "${last_output}")
  endif()
endforeach()
set(plugin_methods paper,mylab_recency:half_life_samples=3,mylab_paper)
foreach(out plugin_a plugin_b)
  run("installed sm7sim compare --plugin (${out})" ${clean_env} ${prefix}/bin/sm7sim compare
      ${prefix}/share/sm7sim/scenes/examples/minimal.yaml --plugin ${plugin_lib} --methods
      ${plugin_methods} --trials 2 --figures none -o ${WORK}/${out})
  file(READ ${WORK}/${out}/compare.json compare_${out})
endforeach()
if(NOT compare_plugin_a STREQUAL compare_plugin_b)
  message(FATAL_ERROR "compare with the plug-in gave other numbers the second time "
                      "(${WORK}/plugin_a, ${WORK}/plugin_b)")
endif()
foreach(i 0 1 2)
  string(JSON name GET "${compare_plugin_a}" conditions 0 methods ${i} method)
  string(JSON placed GET "${compare_plugin_a}" conditions 0 methods ${i} trials_placed)
  if(NOT placed EQUAL 2)
    message(FATAL_ERROR "${name} placed ${placed} of 2 trials with the plug-in (${WORK}/plugin_a)")
  endif()
endforeach()
message(STATUS "method plug-in: its methods placed beside paper, the same numbers twice")
file(REMOVE_RECURSE ${WORK})
