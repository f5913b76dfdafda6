# bench/: Google Benchmark micro-benchmarks, built as build/sm7bench.
file(GLOB SM7_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(SM7_BENCH_SOURCES)
  add_executable(sm7bench ${SM7_BENCH_SOURCES})
  target_link_libraries(sm7bench PRIVATE sm7_app benchmark::benchmark)
  set_target_properties(sm7bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
endif()
