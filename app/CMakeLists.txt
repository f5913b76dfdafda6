# app/: everything a user touches: scenario files, commands, outputs, exit codes.
file(GLOB SM7_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM SM7_APP_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
add_library(sm7_app STATIC ${SM7_APP_SOURCES})
target_include_directories(sm7_app PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sm7_app PUBLIC sm7_sim sm7_controller sm7_vision yaml-cpp nlohmann_json::nlohmann_json
                                     CLI11::CLI11 opencv_imgcodecs)
target_compile_definitions(sm7_app PUBLIC SM7_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(sm7sim main.cpp)
target_link_libraries(sm7sim PRIVATE sm7_app)
# The CLI is left at build/sm7sim.
set_target_properties(sm7sim PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
