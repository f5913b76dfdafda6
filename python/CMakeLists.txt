# python/: the Python package sm7 (its extension in pybind11): scenarios, the simulated cell
# (moves, renders, ground truth), tag detection, the camera fit and whole trials over the same
# libraries as sm7sim, and sm7.dask to run them on a Dask cluster (docs/python.md). Built for
# Debian's interpreter, whose python3-dev, pybind11-dev and python3-numpy it is built and tested
# with, not for whichever python3 comes first on PATH.
set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python the module sm7 is built for")
find_package(Python3 3.11 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.10 CONFIG REQUIRED)

# No link-time optimisation (pybind11's default): the module is one file over static libraries.
set(CMAKE_INTERPROCEDURAL_OPTIMIZATION OFF)
pybind11_add_module(sm7_python MODULE sm7_module.cpp)
target_link_libraries(sm7_python PRIVATE sm7_report sm7_rig sm7_scenario sm7_infra sm7_sim
                                         sm7_controller sm7_vision sm7_core)
# The package sm7 (python/sm7/: __init__.py re-exports the extension sm7._sm7; dask.py) is laid out
# in build/python/sm7/ as it is installed, so PYTHONPATH=build/python finds it:
# build/python/sm7/_sm7.cpython-<version>-<arch>.so beside the package's files.
set(sm7_package_files __init__.py dask.py method.py trials.py)
foreach(file ${sm7_package_files})
  configure_file(sm7/${file} ${PROJECT_BINARY_DIR}/python/sm7/${file} COPYONLY)
endforeach()
set_target_properties(sm7_python PROPERTIES OUTPUT_NAME _sm7
                                            LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python/sm7)
sm7_check_layering(sm7_python FOLDERS python
                   DEPENDS sm7_report sm7_rig sm7_scenario sm7_infra sm7_sim sm7_controller
                           sm7_vision sm7_core)
add_dependencies(sm7_python sm7_python_layering)
install(TARGETS sm7_python LIBRARY DESTINATION ${SM7_INSTALL_PYTHONDIR}/sm7)
list(TRANSFORM sm7_package_files PREPEND sm7/)
install(FILES ${sm7_package_files} DESTINATION ${SM7_INSTALL_PYTHONDIR}/sm7)
