#!/usr/bin/env bash
# Sets up a Debian 12 machine for the SM7 testbed and builds it: installs the Debian packages the
# project needs (only those missing), configures with the `release` CMake preset and builds into build/.
# Safe to run again: it does only what is left to do.
# Usage: scripts/setup.sh [--tests]
#   (nothing)  installs what the program needs and builds sm7sim alone: what the main job needs (its
#              data and the figure scripts are read from the source tree), so a first result comes in
#              minutes
#   --tests    installs the test packages too and builds everything: the tests, the benchmarks and the
#              Python module as well (README's test command; .ci/run)
set -euo pipefail
cd "$(dirname "$0")/.."
# What the program needs to build and to draw its figures (the first command) ...
packages=(
  cmake g++ pkg-config
  libmujoco-dev libosmesa6-dev libeigen3-dev
  libegl-dev libegl-mesa0   # the EGL back end (MUJOCO_GL=egl): headers, and Mesa's EGL for no GPU
  libopencv-core-dev libopencv-imgproc-dev libopencv-imgcodecs-dev libopencv-calib3d-dev
  libopencv-videoio-dev   # the videos of `run --frames` (Motion JPEG AVI through FFmpeg's libavcodec)
  libapriltag-dev libcli11-dev libyaml-cpp-dev nlohmann-json3-dev
  libboost-dev   # Boost.Math, header-only: the chi-square bounds of the `changepoint` method
  libssl-dev     # SHA-256 of the dataset's files
  python3 python3-matplotlib   # the figures (python/sm7_figures)
)
# ... and what the tests, the benchmarks, the Python module and the fuzz targets need as well.
test_packages=(
  libgtest-dev libbenchmark-dev
  pybind11-dev python3-dev python3-numpy python3-pytest
  python3-pil          # tests/dataset_formats reads the PNGs
  python3-distributed  # tests/dask: sm7.dask on a dask.distributed LocalCluster
  clang libclang-rt-14-dev   # the `fuzz` preset (scripts/fuzz.sh): clang++ -fsanitize=fuzzer's runtime
  slurm-wlm munge      # tests/cluster: a private one-node Slurm (scripts/slurm/private_slurm.sh)
)
case "${1:-}" in
  "")
    # The program alone. A build folder configured before keeps its settings (with --tests, its tests
    # stay); a new one leaves out what needs the test packages.
    targets=(--target sm7sim)
    configure=()
    [ -f build/CMakeCache.txt ] || configure=(-DSM7_BUILD_TESTS=OFF -DSM7_BUILD_BENCH=OFF -DSM7_BUILD_PYTHON=OFF) ;;
  --tests)
    packages+=("${test_packages[@]}")
    targets=()
    configure=(-DSM7_BUILD_TESTS=ON -DSM7_BUILD_BENCH=ON -DSM7_BUILD_PYTHON=ON) ;;
  *) echo "setup: expected no argument or --tests, got '$1'" >&2; exit 2 ;;
esac

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}" >&2
  sudo_cmd=()
  [ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
  "${sudo_cmd[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >&2
fi

cmake --preset release "${configure[@]}" >/dev/null
cmake --build --preset release -j "$(nproc)" "${targets[@]}"
