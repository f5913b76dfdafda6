# vision/: images and 3-D points in, pixels and camera models out. No MuJoCo, no OpenGL.
file(GLOB SM7_VISION_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(sm7_vision STATIC ${SM7_VISION_SOURCES})
target_include_directories(sm7_vision PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sm7_vision PUBLIC Eigen3::Eigen opencv_core opencv_imgproc apriltag::apriltag)

# The image type alone (header-only), which sim/ renders into without depending on the algorithm.
add_library(sm7_vision_image INTERFACE)
target_include_directories(sm7_vision_image INTERFACE ${PROJECT_SOURCE_DIR})
