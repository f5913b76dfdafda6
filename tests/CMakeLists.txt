# Tests mirror the source tree: tests/<folder>/ tests <folder>/ and links only that folder's library
# (tests/integration/ links everything). Every file is its own test executable, and its name gives
# its ctest label:
#   test_*.cpp         label `unit`    renders nothing, milliseconds to seconds
#   render_test_*.cpp  label `render`  renders through OSMesa
#   slow_test_*.cpp    label `slow`    long end-to-end runs
# So adding a test is adding a file; nobody edits this list.
set(SM7_TEST_LIBS_vision sm7_vision)
set(SM7_TEST_LIBS_controller sm7_controller)
set(SM7_TEST_LIBS_sim sm7_sim)
set(SM7_TEST_LIBS_app sm7_app)
set(SM7_TEST_LIBS_integration sm7_app)

foreach(folder vision controller sim app integration)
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
    set(target ${folder}_${stem})
    add_executable(${target} ${source} ${helpers})
    target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_link_libraries(${target} PRIVATE ${SM7_TEST_LIBS_${folder}} GTest::gtest GTest::gtest_main)
    target_compile_definitions(${target} PRIVATE SM7_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                 SM7_CLI="${PROJECT_BINARY_DIR}/sm7sim")
    if(folder STREQUAL "app" OR folder STREQUAL "integration")
      add_dependencies(${target} sm7sim)
    endif()
    gtest_discover_tests(${target} TEST_PREFIX "${folder}." PROPERTIES LABELS ${label}
                         DISCOVERY_TIMEOUT 60)
  endforeach()
endforeach()
