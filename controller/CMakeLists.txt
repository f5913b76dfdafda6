# controller/: SM7 kinematics, joint-angle estimation and the vision control loop. No MuJoCo, no OpenGL.
sm7_add_library(sm7_controller FOLDER controller DEPENDS sm7_vision sm7_core
                LIBS Eigen3::Eigen Boost::headers PACKAGE controller)
