# sim/: the MuJoCo world, headless rendering and ground truth. Knows nothing of the algorithm.
sm7_add_library(sm7_sim FOLDER sim DEPENDS sm7_core
                LIBS mujoco::mujoco ${CMAKE_DL_LIBS} Eigen3::Eigen opencv_core opencv_imgproc
                     opencv_imgcodecs opencv_calib3d apriltag::apriltag
                PACKAGE sim)
