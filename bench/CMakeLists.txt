# bench/: Google Benchmark micro-benchmarks (micro/), built as build/sm7bench. The scenario
# benchmark that gates CI is the `bench` command (app/bench/); its baselines are here.
if(SM7_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  file(GLOB SM7_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/micro/*.cpp)
  add_executable(sm7bench ${SM7_BENCH_SOURCES})
  target_link_libraries(sm7bench PRIVATE sm7_dataset sm7_rig sm7_scenario benchmark::benchmark)
  sm7_check_layering(sm7bench FOLDERS bench/micro DEPENDS sm7_dataset sm7_rig sm7_scenario)
  add_dependencies(sm7bench sm7bench_layering)
  set_target_properties(sm7bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
  install(TARGETS sm7bench RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
