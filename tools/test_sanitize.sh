#!/usr/bin/env bash
# The unit tier (ctest -L unit) built with AddressSanitizer and UndefinedBehaviorSanitizer in
# build-asan/ (-DCDDS_SANITIZE=ON, at -O1, only the unit tier's executables); every report,
# leaks included, fails its test.
# Usage: tools/test_sanitize.sh [ctest options, e.g. -R Sha256]
set -euo pipefail
cd "$(dirname "$0")/.."
tools/install-deps.sh
# The ROS nodes and the drive window are not in the unit tier: left out of this build.
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=Release -DCDDS_SANITIZE=ON -DCDDS_ROS=OFF -DCDDS_DRIVE=OFF \
  > build-asan.cmake.log 2>&1 \
  || { cat build-asan.cmake.log; exit 1; }
rm -f build-asan.cmake.log
cmake --build build-asan -j"$(nproc)" --target cdds_unit_tests
cd build-asan
ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1} \
UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1} \
LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$PWD/../tests/lsan.supp} \
  ctest --output-on-failure -j"$(nproc)" -L unit "$@"
