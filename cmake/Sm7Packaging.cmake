# The Debian package: `cpack -G DEB` in build/ makes build/sm7sim_<version>_<arch>.deb of everything
# cmake/Sm7Install.cmake installs, under /usr. Depends: the Debian 12 runtime libraries the programs
# and the Python module load (readelf -d: their NEEDED entries, and dpkg -S of each), Python 3.11 and
# NumPy. Building against the installed libraries also needs the -dev packages of scripts/setup.sh
# (Suggests).
set(CPACK_PACKAGE_NAME sm7sim)
set(CPACK_PACKAGE_VENDOR "The SM7 testbed authors")
set(CPACK_PACKAGE_CONTACT "The SM7 testbed authors")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "SM7 SCARA vision-control testbed: MuJoCo simulation, camera-space manipulation")
set(CPACK_PACKAGE_DESCRIPTION
    "A headless, reproducible MuJoCo simulation of a Samsung SM7 SCARA placed by an uncalibrated
vision control algorithm (camera-space manipulation) with three simulated cameras rendered through
OSMesa (or EGL, on a GPU, with MUJOCO_GL=egl) and an AprilTag found by libapriltag. The programs sm7sim and sm7bench, the static libraries
with their headers, CMake package (find_package(sm7sim)) and pkg-config file, the Python module sm7,
and the robot model and scenarios in /usr/share/sm7sim.")
set(CPACK_RESOURCE_FILE_LICENSE ${PROJECT_SOURCE_DIR}/LICENSE)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)  # sm7sim_<version>_<arch>.deb
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
set(CPACK_DEBIAN_PACKAGE_DEPENDS
    "libc6 (>= 2.34), libstdc++6 (>= 12), libgcc-s1, libmujoco2.2.2, libosmesa6, libegl1, libopencv-core406, libopencv-imgproc406, libopencv-imgcodecs406, libopencv-videoio406, libopencv-calib3d406, libapriltag3, libyaml-cpp0.7, libbenchmark1debian, python3 (>= 3.11), python3 (<< 3.12), python3-numpy")
# EGL without a GPU driver's own: Mesa's (llvmpipe); matplotlib draws the figures of every command
# (without it the results are written and the figures are not, with a message saying so).
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "libegl-mesa0, python3-matplotlib")
set(CPACK_DEBIAN_PACKAGE_SUGGESTS
    "libmujoco-dev, libosmesa6-dev, libegl-dev, libeigen3-dev, libopencv-core-dev, libopencv-imgproc-dev, libopencv-imgcodecs-dev, libopencv-videoio-dev, libopencv-calib3d-dev, libapriltag-dev, libyaml-cpp-dev, nlohmann-json3-dev, libboost-dev, pkg-config, cmake")
set(CPACK_GENERATOR DEB)
include(CPack)
