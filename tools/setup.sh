#!/usr/bin/env bash
# Installs the Debian 12 packages vgrasp needs, by profile:
#   tools/setup.sh main   what the quick start's main job needs to build and run the `vgrasp`
#                         command line (simulation, perception, planning, figures, 3D pages)
#   tools/setup.sh [all]  everything: main, plus the test suites, the hardware backend's ROS1,
#                         classifier training, Slurm, the sanitizer toolchain and headless Chromium
# Idempotent: packages already present are skipped, and `apt-get update` runs only when something
# is missing. Works as root or through sudo. Prints "setup.sh: installed N" when it installed.
set -euo pipefail
profile=${1:-all}

MAIN=(
  # toolchain
  build-essential cmake ninja-build pkg-config ca-certificates
  # simulation and off-screen rendering (EGL on Mesa's surfaceless platform)
  libmujoco-dev libegl-dev libegl-mesa0 libgl1-mesa-dri libopengl-dev libgles-dev
  # geometry, perception, images, meshes; ChArUco (OpenCV contrib's aruco) for the extrinsic
  # calibration command, which the command line always has
  libeigen3-dev libpcl-dev liboctomap-dev libopencv-dev libopencv-contrib-dev libassimp-dev
  # configuration, logging, results
  libyaml-cpp-dev libspdlog-dev libfmt-dev nlohmann-json3-dev libhdf5-dev
  # motion planning (the fallback when a straight joint-space path collides)
  libompl-dev
  # the classifier's runtime (oneDNN, Intel's deep-learning primitives; step VI)
  libdnnl-dev
  # result figures, and the detection pages (--html): three.js from Debian
  python3-matplotlib libjs-three
)
REST=(
  git
  # hardware backend (ROS1 from Debian): roscpp, actionlib, the message definitions and C++
  # generators for the carried kinova_msgs, rosmaster for the end-to-end tests
  libroscpp-dev libactionlib-dev libsensor-msgs-dev libgeometry-msgs-dev libactionlib-msgs-dev
  libstd-msgs-dev ros-geometry-msgs ros-actionlib-msgs ros-std-msgs python3-genmsg python3-gencpp
  python3-rosmaster
  # classifier training (Debian's PyTorch, run with /usr/bin/python3) and its data
  python3-torch python3-onnx python3-h5py python3-numpy python3-yaml
  # tests and benchmarks (valgrind: callgrind's client requests in vgrasp_bench_detection --profile)
  libgtest-dev libgmock-dev valgrind
  # Slurm job arrays (--slurm) and their tests: a real single-node Slurm with munge
  slurmctld slurmd slurm-client munge
  # the sanitize preset: clang with its sanitizer runtimes (ASan, UBSan) and libFuzzer (tests/fuzz)
  clang libclang-rt-14-dev libfuzzer-14-dev
  # the detection pages' test: headless Chromium
  chromium
)

case "$profile" in
  main) PACKAGES=("${MAIN[@]}") ;;
  all) PACKAGES=("${MAIN[@]}" "${REST[@]}") ;;
  *) echo "setup.sh: unknown profile '$profile' (expected 'main' or 'all')" >&2; exit 2 ;;
esac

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
  echo "setup.sh: all ${#PACKAGES[@]} packages of profile '$profile' present"
  exit 0
fi
echo "setup.sh: installing ${#missing[@]} packages of profile '$profile' (with their dependencies): ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -q
# One line per package unpacked and set up, so a long install shows that it moves.
$SUDO apt-get install -y -q --no-install-recommends "${missing[@]}" | grep --line-buffered -E '^(Setting up|Need to get|[0-9]+ upgraded)' || true
# grep's status is not the install's: check that everything is there now.
for p in "${missing[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" ||
    { echo "setup.sh: $p did not install (apt-get install failed; see above)" >&2; exit 1; }
done
echo "setup.sh: installed ${#missing[@]}"
