#!/usr/bin/env bash
# Builds the libFuzzer targets of tests/fuzz in build-fuzz/ (clang; ASan and UBSan) and runs
# them. Without arguments: ctest's smoke runs (label fuzz, a few seconds per target, as CI).
# With SECONDS: each target for that long in turn, from its seeds and its corpus
# (build-fuzz/tests/fuzz/corpus_<name>/, kept between runs), logging to
# build-fuzz/tests/fuzz/<name>.log, then prints each target's last stats line (executions,
# coverage, features, corpus); findings (crash-*, timeout-*, leak-*) stay in build-fuzz/tests/fuzz/.
# Usage: tools/fuzz.sh [SECONDS [TARGET ...]]   (targets: config world sweep_space actor_file policy_act
#   scan_mapping joystick)
set -euo pipefail
cd "$(dirname "$0")/.."
tools/install-deps.sh
CC=clang CXX=clang++ cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=Release -DCDDS_FUZZ=ON \
  -DCDDS_BUILD_TESTS=OFF > build-fuzz.cmake.log 2>&1 || { cat build-fuzz.cmake.log; exit 1; }
rm -f build-fuzz.cmake.log
targets=(config world sweep_space actor_file policy_act scan_mapping joystick)
cmake --build build-fuzz -j"$(nproc)" --target "${targets[@]/#/fuzz_}"
if [ $# -eq 0 ]; then
  cd build-fuzz && exec ctest --output-on-failure -L fuzz
fi
seconds=$1
shift
[ $# -eq 0 ] || targets=("$@")
dir=build-fuzz/tests/fuzz
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$PWD/tests/lsan.supp}
# A corrupt HDF5 file makes libhdf5 ask malloc for sizes read from it; it copes with NULL, as it
# gets outside ASan (tests/fuzz/CMakeLists.txt).
export ASAN_OPTIONS=${ASAN_OPTIONS:-allocator_may_return_null=1}
status=0
for t in "${targets[@]}"; do
  mkdir -p "$dir/corpus_$t"
  echo "fuzz: $t for $seconds s"
  (cd "$dir" && ./"fuzz_$t" -max_total_time="$seconds" -timeout=20 -rss_limit_mb=2048 \
     -print_final_stats=1 "corpus_$t" "../../../tests/fuzz/$t" > "$t.log" 2>&1) || status=1
  grep -E "^#[0-9]+.*(DONE|pulse|NEW|REDUCE)" "$dir/$t.log" | tail -1
  grep -E "^stat::number_of_executed_units|^stat::peak_rss_mb|ERROR|SUMMARY" "$dir/$t.log" || true
done
exit $status
