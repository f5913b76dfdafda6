# sim/: the MuJoCo world, headless rendering and ground truth. Knows nothing of the algorithm.
file(GLOB SM7_SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(sm7_sim STATIC ${SM7_SIM_SOURCES})
target_include_directories(sm7_sim PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sm7_sim PUBLIC sm7_vision_image mujoco::mujoco PkgConfig::OSMESA Eigen3::Eigen opencv_core opencv_imgproc
                                     opencv_imgcodecs apriltag::apriltag)
target_compile_definitions(sm7_sim PUBLIC SM7_DEFAULT_MODELS_DIR="${SM7_MODELS_DIR}")
