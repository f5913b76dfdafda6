# controller/: SM7 kinematics, joint-angle estimation and the vision control loop. No MuJoCo, no OpenGL.
sm7_add_library(sm7_controller FOLDER controller DEPENDS sm7_vision sm7_core
                LIBS Eigen3::Eigen Boost::headers PACKAGE controller)
# sm7::method_sdk: what a method plug-in links (controller/method_plugin.hpp): the method interface,
# the registry's types and the fit and estimator functions, with their dependencies. The static
# libraries are position-independent (CMAKE_POSITION_INDEPENDENT_CODE), so a shared library may
# take them in.
add_library(sm7_method_sdk INTERFACE)
target_link_libraries(sm7_method_sdk INTERFACE sm7_controller)
set_target_properties(sm7_method_sdk PROPERTIES EXPORT_NAME method_sdk)
add_library(sm7::method_sdk ALIAS sm7_method_sdk)
install(TARGETS sm7_method_sdk EXPORT sm7simTargets)
