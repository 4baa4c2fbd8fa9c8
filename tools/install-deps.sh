#!/usr/bin/env bash
# Installs every package cdds needs to build, test and run, from Debian 12's archive, and the
# arm64 sysroot of the cross build (docs/arm64.md).
# Idempotent: packages already present are left alone and apt-get is skipped entirely; the
# sysroot is rebuilt only when missing or when its packages' versions change.
# Usage: tools/install-deps.sh [--arm64]   (--arm64: only what the cross build needs)
set -euo pipefail
cd "$(dirname "$0")/.."
arm64_only=0
case "${1:-}" in
  "") ;;
  --arm64) arm64_only=1 ;;
  *) echo "install-deps: unknown argument '$1' (usage: tools/install-deps.sh [--arm64])" >&2; exit 2 ;;
esac
cross_packages=(
  g++-aarch64-linux-gnu  # Debian's cross compiler for aarch64-linux-gnu (and its libc, libstdc++)
  qemu-user              # qemu-aarch64: runs the cross-built programs in the cross tests
  file                   # checks that the cross-built programs are aarch64
)
packages=(
  build-essential cmake pkg-config
  libeigen3-dev      # Eigen 3.4: linear algebra for the networks
  libbox2d-dev       # Box2D 2.4: the 2D physics simulator
  libhdf5-dev        # HDF5: checkpoints and exported policies
  hdf5-tools         # h5dump, h5ls: the tests check that a file with its digest (a user block) reads in them
  libyaml-cpp-dev    # yaml-cpp: configs and world files
  libcli11-dev       # CLI11: the command line
  libgtest-dev libgmock-dev  # GoogleTest: the test suite
  parallel           # GNU parallel: hyper-parameter sweeps
  jq                 # jq: reads trial summaries in sweep reports
  rsync              # rsync: sweeps without a shared filesystem (GNU parallel's --return)
  clang libclang-rt-14-dev libomp-14-dev  # clang 14, libFuzzer and OpenMP for it: tools/fuzz.sh
  # ROS 1 (Noetic-era 1.15 packages of Debian 12): the nodes of src/ros/ and their tests
  ros-core           # roscore/rosmaster, rostopic, rosbag, roslaunch command-line tools
  libroscpp-dev librosbag-dev libtf2-ros-dev libdiagnostic-updater-dev
  libsensor-msgs-dev libnav-msgs-dev libgeometry-msgs-dev libdiagnostic-msgs-dev
  libros-rosgraph-msgs-dev libvisualization-msgs-dev  # (people's markers of cdds_sim_node)
  python3-sensor-msgs python3-nav-msgs python3-geometry-msgs python3-diagnostic-msgs
  python3-rosgraph-msgs python3-visualization-msgs  # message classes for rostopic and rosbag on these topics
  # The sweeps' real engines, for their tests (a private Slurm cluster, ssh logins on loopback)
  slurm-wlm munge openssh-server openssh-client
  python3-optuna     # Optuna: the TPE and random samplers and the median pruner of tools/sweep.sh
  python3-onnx python3-numpy  # onnx.checker and a numpy evaluator: cdds export --onnx's test
  libopenblas-dev    # OpenBLAS: the RLtools anchor of tools/bench_rltools.sh (docs/td3.md)
  python3-torch python3-threadpoolctl  # PyTorch 1.13 and its BLAS's kernel: tools/bench_pytorch_td3.py
  libsdl2-dev        # SDL2: cdds drive's window, game controllers and keyboard
  xvfb xauth         # Xvfb: cdds drive's window test without a screen
  "${cross_packages[@]}"
)
[ $arm64_only -eq 0 ] || packages=("${cross_packages[@]}")
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
else
  echo "install-deps: installing ${missing[*]}"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
tools/arm64_sysroot.sh
