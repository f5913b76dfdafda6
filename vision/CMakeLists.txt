# vision/: images and 3-D points in, pixels and camera models out. No MuJoCo, no OpenGL.
sm7_add_library(sm7_vision FOLDER vision DEPENDS sm7_core
                LIBS Eigen3::Eigen opencv_core opencv_imgproc apriltag::apriltag PACKAGE vision)
