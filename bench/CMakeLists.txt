# bench/: measurement of speed and accuracy.
#   suite/  the scenario benchmark behind `sm7sim bench`: the fixed suite measured (measure.cpp)
#           and gated against a committed baseline (gate.cpp); always built, the CLI runs it.
#   micro/  Google Benchmark micro-benchmarks, built as build/sm7bench.
sm7_add_library(sm7_bench_suite FOLDER bench/suite DEPENDS sm7_rig sm7_scenario sm7_infra)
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
