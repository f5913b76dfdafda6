# core/: the vocabulary every folder shares: the image type and its pixel convention, angle units,
# seeds and the platform-independent random numbers drawn from them. Depends on nothing.
sm7_add_library(sm7_core FOLDER core)
