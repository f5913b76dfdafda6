# core/: the vocabulary every folder shares: the image type and its pixel convention, angle units,
# seeds and the platform-independent random numbers drawn from them, and where the data folder
# (models/, scenes/) is: its lookup asks the loader where this code is (dladdr). Depends on nothing.
sm7_add_library(sm7_core FOLDER core LIBS ${CMAKE_DL_LIBS} PACKAGE core)
