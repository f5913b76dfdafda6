#!/usr/bin/env bash
# Sets up a Debian 12 machine for the SM7 testbed and builds it: installs the Debian packages the
# project needs (only those missing), configures with the `release` CMake preset and builds into build/.
# Safe to run again: it does only what is left to do.
# Usage: scripts/setup.sh [--tests]
#   (nothing)  builds the program, sm7sim, alone: what the main job needs (its data and the figure
#              scripts are read from the source tree), so a first result comes in minutes
#   --tests    builds everything: the tests, the benchmarks and the Python module as well (README's
#              test command; .ci/run)
set -euo pipefail
cd "$(dirname "$0")/.."
targets=(--target sm7sim)
case "${1:-}" in
  "") ;;
  --tests) targets=() ;;
  *) echo "setup: expected no argument or --tests, got '$1'" >&2; exit 2 ;;
esac

packages=(
  cmake g++ pkg-config
  libmujoco-dev libosmesa6-dev libeigen3-dev
  libegl-dev libegl-mesa0   # the EGL back end (MUJOCO_GL=egl): headers, and Mesa's EGL for no GPU
  libopencv-core-dev libopencv-imgproc-dev libopencv-imgcodecs-dev libopencv-calib3d-dev
  libopencv-videoio-dev   # the videos of `run --frames` (Motion JPEG AVI through FFmpeg's libavcodec)
  libapriltag-dev libcli11-dev libyaml-cpp-dev nlohmann-json3-dev
  libboost-dev   # Boost.Math, header-only: the chi-square bounds of the `changepoint` method
  libgtest-dev libbenchmark-dev libssl-dev
  pybind11-dev python3-dev python3-numpy python3-pytest
  python3-matplotlib   # the figures (python/sm7_figures)
  python3-pil          # tests/dataset_formats reads the PNGs (matplotlib needs it too)
  clang libclang-rt-14-dev   # the `fuzz` preset (scripts/fuzz.sh): clang++ -fsanitize=fuzzer's runtime
)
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

cmake --preset release >/dev/null
cmake --build --preset release -j "$(nproc)" "${targets[@]}"
