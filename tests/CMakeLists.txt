# Tests mirror the source tree: tests/<folder>/ tests <folder>/ and links only that folder's library
# (tests/integration/ links the simulator adapter and everything below it). Every file is its own
# test executable, and its name gives its ctest label:
#   test_*.cpp         label `unit`    renders nothing, milliseconds to seconds
#   render_test_*.cpp  label `render`  renders through OSMesa
#   slow_test_*.cpp    label `slow`    long end-to-end runs
# So adding a test is adding a file; nobody edits this list. support_*.cpp beside the tests are
# compiled into each test of their folder; tests/support/ (running the real sm7sim, scratch
# folders, reading CSV files) into every test.
set(SM7_TEST_FOLDERS core vision controller sim app/infra app/scenario app/rig app/report app/dataset
                     app/sweep app/bench app/cli app/plugin integration)
set(SM7_TEST_LIBS_core sm7_core)
set(SM7_TEST_LIBS_vision sm7_vision)
set(SM7_TEST_LIBS_controller sm7_controller)
set(SM7_TEST_LIBS_sim sm7_sim)
set(SM7_TEST_LIBS_app/infra sm7_infra)
set(SM7_TEST_LIBS_app/scenario sm7_scenario)
set(SM7_TEST_LIBS_app/rig sm7_rig)
set(SM7_TEST_LIBS_app/report sm7_report)
set(SM7_TEST_LIBS_app/dataset sm7_dataset)
set(SM7_TEST_LIBS_app/sweep sm7_sweep)
set(SM7_TEST_LIBS_app/bench sm7_bench)
set(SM7_TEST_LIBS_app/cli sm7_cli)
set(SM7_TEST_LIBS_app/plugin sm7_plugin)
set(SM7_TEST_LIBS_integration sm7_rig)

add_library(sm7_test_support STATIC ${CMAKE_CURRENT_SOURCE_DIR}/support/support_cli.cpp
                                     ${CMAKE_CURRENT_SOURCE_DIR}/support/support_bad_input.cpp
                                     ${CMAKE_CURRENT_SOURCE_DIR}/support/support_csv.cpp
                                     ${CMAKE_CURRENT_SOURCE_DIR}/support/support_crash.cpp)
target_include_directories(sm7_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(sm7_test_support PUBLIC GTest::gtest)  # support_bad_input checks with EXPECT_*
target_compile_definitions(sm7_test_support PUBLIC SM7_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                   SM7_CLI="${PROJECT_BINARY_DIR}/sm7sim")

# The test plug-ins the tests of app/plugin load (SM7_TEST_PLUGIN_DIR, SM7_TEST_PLUGINS).
add_subdirectory(app/plugin/plugins)

foreach(folder ${SM7_TEST_FOLDERS})
  string(REPLACE "/" "_" folder_id ${folder})
  # A test may include only from the folders its library may (and its neighbours in tests/).
  sm7_check_layering(tests_${folder_id} FOLDERS tests/${folder} DEPENDS ${SM7_TEST_LIBS_${folder}})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*test_*.cpp)
  file(GLOB helpers CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/support_*.cpp)
  foreach(source ${sources})
    get_filename_component(stem ${source} NAME_WE)
    if(stem MATCHES "^render_test_")
      set(label render)
    elseif(stem MATCHES "^slow_test_")
      set(label slow)
    elseif(stem MATCHES "^test_")
      set(label unit)
    else()
      continue()
    endif()
    set(target ${folder_id}_${stem})
    if(label STREQUAL unit)
      list(APPEND SM7_UNIT_TEST_TARGETS ${target})
    endif()
    add_executable(${target} ${source} ${helpers})
    target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_link_libraries(${target} PRIVATE ${SM7_TEST_LIBS_${folder}} sm7_test_support
                                            GTest::gtest GTest::gtest_main)
    # Tests that run the real program need it built first; every test, its folder's include check.
    add_dependencies(${target} sm7sim tests_${folder_id}_layering)
    if(folder STREQUAL "app/plugin")
      add_dependencies(${target} ${SM7_TEST_PLUGINS})
      target_compile_definitions(${target} PRIVATE SM7_TEST_PLUGIN_DIR="${SM7_TEST_PLUGIN_DIR}")
    endif()
    string(REPLACE "/" "." prefix ${folder})
    gtest_discover_tests(${target} TEST_PREFIX "${prefix}." PROPERTIES LABELS ${label}
                         DISCOVERY_TIMEOUT 60)
  endforeach()
endforeach()
# The `unit` tests' executables alone (and sm7sim, which they run): what the sanitizer build makes
# (CMakePresets.json, build preset asan-unit), since only the `unit` tests run under the sanitizers.
add_custom_target(sm7_unit_tests)
add_dependencies(sm7_unit_tests sm7sim ${SM7_UNIT_TEST_TARGETS})

# The build's include rule itself (cmake/Sm7Layering.cmake) can fail.
add_test(NAME layering.RefusesAnIncludeAgainstTheArrows
         COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR}
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/layering-test -P
                 ${CMAKE_CURRENT_SOURCE_DIR}/layering/test_layering.cmake)
set_tests_properties(layering.RefusesAnIncludeAgainstTheArrows PROPERTIES LABELS unit)
# Every test name is readable and stable: no parameter shown as its bytes (tests/suite/test_names.cmake).
add_test(NAME tests.EveryNameIsReadable
         COMMAND ${CMAKE_COMMAND} -DBUILD=${PROJECT_BINARY_DIR} -P
                 ${CMAKE_CURRENT_SOURCE_DIR}/suite/test_names.cmake)
set_tests_properties(tests.EveryNameIsReadable PROPERTIES LABELS unit)

# The installed package, used as a user would (tests/package/test_package.cmake): installed into a
# scratch prefix, run from there, and built against by tests/consumer/. Not under the sanitizers:
# the consumer is an ordinary build.
if(NOT SM7_SANITIZE)
  set(package_args -DROOT=${PROJECT_SOURCE_DIR} -DBUILD=${PROJECT_BINARY_DIR}
                   -DWORK=${CMAKE_CURRENT_BINARY_DIR}/package-test -DLIBDIR=${CMAKE_INSTALL_LIBDIR})
  if(SM7_BUILD_PYTHON)
    list(APPEND package_args -DPYTHON=${Python3_EXECUTABLE} -DPYTHONDIR=${SM7_INSTALL_PYTHONDIR})
  endif()
  add_test(NAME package.InstallsRunsAndBuildsAConsumer
           COMMAND ${CMAKE_COMMAND} ${package_args} -P
                   ${CMAKE_CURRENT_SOURCE_DIR}/package/test_package.cmake)
  set_tests_properties(package.InstallsRunsAndBuildsAConsumer PROPERTIES LABELS slow TIMEOUT 1200)
endif()

# The Slurm job scripts (scripts/slurm/): run outside Slurm or with a variable unset, each exits 2
# naming it (tests/cluster/job_scripts_test.sh, no Slurm needed); and on a real Slurm, a private
# one-node cluster the test starts and stops (tests/cluster/slurm_test.sh: its own munged, slurmctld
# and slurmd under a temporary folder, never a system Slurm; half a minute or so on two cores), the
# sharded dataset and sweep merged equal their unsharded runs. The second runs as root (slurmd does)
# and needs Debian's slurm-wlm and munge: without them it fails, it is never skipped.
add_test(NAME cluster.JobScriptsNameAMissingVariable
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cluster/job_scripts_test.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(cluster.JobScriptsNameAMissingVariable PROPERTIES LABELS unit)
add_test(NAME cluster.SlurmShardsMergeToTheUnshardedRun
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cluster/slurm_test.sh $<TARGET_FILE:sm7sim>
                 ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/cluster-test)
set_tests_properties(cluster.SlurmShardsMergeToTheUnshardedRun PROPERTIES LABELS cluster TIMEOUT 300)

# The Python module (tests/python/, pytest) with the interpreter it is built for. pytest and NumPy
# are required: without them the test fails, it is never skipped. Nothing is written into the
# source tree (no .pytest_cache, no __pycache__).
if(SM7_BUILD_PYTHON)
  add_test(NAME python.pytest
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(python.pytest PROPERTIES
    LABELS render
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1;SM7_CLI=${PROJECT_BINARY_DIR}/sm7sim")
  # sm7.dask (tests/dask/) on a dask.distributed LocalCluster of two worker processes, against the
  # same commands unsharded (some 20 s on two cores). Without python3-distributed it fails.
  add_test(NAME python.dask
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/dask)
  set_tests_properties(python.dask PROPERTIES
    LABELS render
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1;SM7_CLI=${PROJECT_BINARY_DIR}/sm7sim")
endif()

# The figure scripts (python/sm7_figures) under pytest (tests/figures/), with Debian's interpreter,
# the one python3-matplotlib is installed for. Without pytest, matplotlib or numpy this test fails
# (it does not skip): scripts/setup.sh installs them.
set(SM7_TEST_PYTHON /usr/bin/python3 CACHE FILEPATH "The Python that runs tests/figures (pytest)")
add_test(NAME python.figures
         COMMAND ${SM7_TEST_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/figures)
set_tests_properties(python.figures PROPERTIES LABELS unit ENVIRONMENT PYTHONDONTWRITEBYTECODE=1)

# A dataset's BOP and COCO files read back as a user's tool reads them (tests/dataset_formats/,
# pytest with Debian's interpreter, NumPy and PIL): made by the real sm7sim, so labelled render.
add_test(NAME python.dataset_formats
         COMMAND ${SM7_TEST_PYTHON} -m pytest -q -p no:cacheprovider
                 ${CMAKE_CURRENT_SOURCE_DIR}/dataset_formats)
set_tests_properties(python.dataset_formats PROPERTIES LABELS render
  ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1;SM7_CLI=${PROJECT_BINARY_DIR}/sm7sim")

# The results tables of README.md and docs/ (scripts/docs_tables.py): each equals its rendering of the
# command output kept in docs/data/, and the check fails when a table or its data is edited by hand.
add_test(NAME docs.TablesEqualTheirData
         COMMAND ${SM7_TEST_PYTHON} -m pytest -q -p no:cacheprovider
                 ${CMAKE_CURRENT_SOURCE_DIR}/docs/test_docs_tables.py)
set_tests_properties(docs.TablesEqualTheirData PROPERTIES LABELS unit
  ENVIRONMENT PYTHONDONTWRITEBYTECODE=1)
# The shell blocks of README.md and docs/: each marked runnable or not (with the reason), and the
# runner's reductions and reports (tests/docs/runnable_blocks.py); then every runnable block run at the
# size its marker states against this build, in a scratch copy of the root (a minute or so on two
# cores; the module too, for python.md's test command).
add_test(NAME docs.ShellBlocksMarked
         COMMAND ${SM7_TEST_PYTHON} -m pytest -q -p no:cacheprovider
                 ${CMAKE_CURRENT_SOURCE_DIR}/docs/test_runnable_blocks.py)
set_tests_properties(docs.ShellBlocksMarked PROPERTIES LABELS "unit;docs"
  ENVIRONMENT PYTHONDONTWRITEBYTECODE=1)
add_test(NAME docs.RunnableBlocksRun
         COMMAND ${SM7_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/docs/runnable_blocks.py
                 --sm7sim $<TARGET_FILE:sm7sim>)
# (no bytecode or pytest cache written into the source tree the scratch folder links)
set_tests_properties(docs.RunnableBlocksRun PROPERTIES LABELS "render;docs" TIMEOUT 900
  ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1;PYTEST_ADDOPTS=-p no:cacheprovider")
# The paper's data in docs/data/paper/ equal a new run of `sm7sim paper` byte for byte (about a
# minute on two cores), so a change of the paper method's numbers fails until the tables say them.
add_test(NAME docs.PaperDataEqualANewRun
         COMMAND ${SM7_TEST_PYTHON} ${PROJECT_SOURCE_DIR}/scripts/docs_tables.py rerun paper
                 --sm7sim $<TARGET_FILE:sm7sim>)
set_tests_properties(docs.PaperDataEqualANewRun PROPERTIES LABELS slow TIMEOUT 900)
# The example dataset's summary in docs/data/dataset-occlusion/ equals a new run of its 300 samples
# byte for byte (the dataset is seeded and the same whatever --jobs; a minute or so on two cores).
add_test(NAME docs.DatasetDataEqualANewRun
         COMMAND ${SM7_TEST_PYTHON} ${PROJECT_SOURCE_DIR}/scripts/docs_tables.py rerun dataset-occlusion
                 --sm7sim $<TARGET_FILE:sm7sim>)
set_tests_properties(docs.DatasetDataEqualANewRun PROPERTIES LABELS slow TIMEOUT 900)
