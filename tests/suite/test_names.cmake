# Every test's name in ctest's list is readable and the same at every build: a parameterised case
# whose parameter gtest cannot print shows as its memory bytes ("# GetParam() = 56-byte object
# <B8-14 ...>"), different at each build, and ctest pads its output to the longest name. Run by ctest:
#   cmake -DBUILD=<build tree> -P test_names.cmake
cmake_minimum_required(VERSION 3.25)
execute_process(COMMAND ${CMAKE_CTEST_COMMAND} --test-dir ${BUILD} -N RESULT_VARIABLE rc
                OUTPUT_VARIABLE listed ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "ctest -N failed (${rc}):\n${err}")
endif()
string(REGEX MATCHALL "Test +#[0-9]+: [^\n]*-byte object <[^\n]*" unreadable "${listed}")
if(unreadable)
  list(JOIN unreadable "\n" unreadable)
  message(FATAL_ERROR "tests named by their parameter's bytes (give the parameter a PrintTo):\n"
                      "${unreadable}")
endif()
string(REGEX MATCHALL "Test +#[0-9]+: " counted "${listed}")
list(LENGTH counted n)
if(n LESS 100)
  message(FATAL_ERROR "ctest -N listed ${n} tests, expected the whole suite:\n${listed}")
endif()
message(STATUS "${n} test names, none carries a parameter's bytes")
