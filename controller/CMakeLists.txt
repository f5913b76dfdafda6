# controller/: SM7 kinematics, joint-angle estimation and the vision control loop. No MuJoCo, no OpenGL.
file(GLOB SM7_CONTROLLER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(sm7_controller STATIC ${SM7_CONTROLLER_SOURCES})
target_include_directories(sm7_controller PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sm7_controller PUBLIC sm7_vision Eigen3::Eigen)
