# fuzz/: libFuzzer targets of the loaders of the user's files (app/scenario/): one executable per
# loader, built by the `fuzz` preset (clang, SM7_BUILD_FUZZ=ON) and run by scripts/fuzz.sh, which
# seeds them from the committed examples. An input may be refused only with UserError, the
# documented bad-input error (app/infra/errors.hpp); any other exception, a crash, a leak or a
# sanitizer report stops the run as a failure.
sm7_check_layering(sm7_fuzz FOLDERS fuzz DEPENDS sm7_scenario)
foreach(loader scenario dataset_spec samples_csv)
  set(target sm7_fuzz_${loader})
  add_executable(${target} fuzz_${loader}.cpp fuzz_input.cpp)
  target_link_libraries(${target} PRIVATE sm7_scenario)
  # The fuzzer's main and its coverage feedback for these executables; the libraries they link are
  # instrumented for coverage only (-fsanitize=fuzzer-no-link, top-level CMakeLists.txt).
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  set_target_properties(${target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
  add_dependencies(${target} sm7_fuzz_layering)
  list(APPEND SM7_FUZZ_TARGETS ${target})
endforeach()
add_custom_target(sm7_fuzz DEPENDS ${SM7_FUZZ_TARGETS})
