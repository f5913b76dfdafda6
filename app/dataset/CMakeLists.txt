# app/dataset/: labelled occlusion datasets: draws, one sample's render and labels, the folder on
# disk, the dataset-level files (COCO, BOP, CSV, summaries) and the dataset commands.
sm7_add_library(sm7_dataset FOLDER app/dataset
                DEPENDS sm7_report sm7_rig sm7_scenario sm7_infra sm7_sim sm7_controller sm7_vision
                LIBS opencv_imgproc)
# SHA-256 of the sample files and of the spec (sha256.cpp): OpenSSL's libcrypto (libssl-dev).
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
target_link_libraries(sm7_dataset PRIVATE OpenSSL::Crypto)
