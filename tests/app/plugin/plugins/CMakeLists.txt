# The test plug-ins (tests/app/plugin/): MODULE libraries built against the tree's sm7::method_sdk,
# left in one folder (SM7_TEST_PLUGIN_DIR) as lib<name>.so:
#   good           examples/method_plugin/ itself (mylab_recency, mylab_paper)
#   other_version  built for interface version 999
#   no_methods     exports no sm7_method_plugin_methods
#   clash          names a method `paper`, as a built-in is named
#   bad_spec       a parameter's default outside its range
#   failing        methods that throw and segfault
set(SM7_TEST_PLUGIN_DIR ${CMAKE_CURRENT_BINARY_DIR}/lib PARENT_SCOPE)
set(SM7_TEST_PLUGINS)
foreach(name good other_version no_methods clash bad_spec failing)
  if(name STREQUAL good)
    set(source ${PROJECT_SOURCE_DIR}/examples/method_plugin/recency_method.cpp)
  else()
    set(source ${CMAKE_CURRENT_SOURCE_DIR}/${name}.cpp)
  endif()
  add_library(sm7_test_plugin_${name} MODULE ${source})
  target_link_libraries(sm7_test_plugin_${name} PRIVATE sm7::method_sdk)
  set_target_properties(sm7_test_plugin_${name} PROPERTIES OUTPUT_NAME ${name}
                        LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/lib)
  list(APPEND SM7_TEST_PLUGINS sm7_test_plugin_${name})
endforeach()
set(SM7_TEST_PLUGINS ${SM7_TEST_PLUGINS} PARENT_SCOPE)
