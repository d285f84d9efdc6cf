#!/usr/bin/env bash
# Installs every Debian package vgrasp needs to build, test and run (Debian 12).
# Idempotent: packages already present are skipped by apt. Works as root or through sudo.
set -euo pipefail

PACKAGES=(
  # toolchain
  build-essential cmake ninja-build pkg-config git ca-certificates
  # simulation and off-screen rendering (EGL on Mesa's surfaceless platform)
  libmujoco-dev libegl-dev libegl-mesa0 libgl1-mesa-dri libopengl-dev libgles-dev
  # geometry, perception, images, meshes
  libeigen3-dev libpcl-dev liboctomap-dev libopencv-dev libassimp-dev
  # configuration, logging, results
  libyaml-cpp-dev libspdlog-dev libfmt-dev nlohmann-json3-dev libhdf5-dev
  # motion planning (the fallback when a straight joint-space path collides)
  libompl-dev
  # hardware backend (ROS1 from Debian): roscpp, actionlib, the message definitions and C++
  # generators for the carried kinova_msgs, rosmaster for the end-to-end tests; ChArUco (OpenCV
  # contrib's aruco) for the extrinsic calibration tool
  libroscpp-dev libactionlib-dev libsensor-msgs-dev libgeometry-msgs-dev libactionlib-msgs-dev
  libstd-msgs-dev ros-geometry-msgs ros-actionlib-msgs ros-std-msgs python3-genmsg python3-gencpp
  python3-rosmaster libopencv-contrib-dev
  # result figures
  python3-matplotlib
  # classifier training (Debian's PyTorch, run with /usr/bin/python3) and its data
  python3-torch python3-onnx python3-h5py python3-numpy python3-yaml
  # tests and benchmarks (valgrind: callgrind's client requests in vgrasp_bench_detection --profile)
  libgtest-dev libgmock-dev valgrind
  # Slurm job arrays (--slurm) and their tests: a real single-node Slurm with munge
  slurmctld slurmd slurm-client munge
  # the sanitize preset: clang with its sanitizer runtimes (ASan, UBSan) and libFuzzer (tests/fuzz)
  clang libclang-rt-14-dev libfuzzer-14-dev
  # the detection pages (--html): three.js from Debian, and headless Chromium for their test
  libjs-three chromium
)

SUDO=""
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null || { echo "setup.sh: not root and no sudo; run as root" >&2; exit 1; }
  SUDO="sudo"
fi

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup.sh: all ${#PACKAGES[@]} packages present"
  exit 0
fi
echo "setup.sh: installing ${#missing[@]} packages: ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -q
$SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
