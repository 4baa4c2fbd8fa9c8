#!/usr/bin/env bash
# The anchors' environment (issue 37): tools/bench_rltools.sh runs RLtools' example with
# OPENBLAS_CORETYPE and OPENBLAS_L2_SIZE unset, so that OpenBLAS picks its kernel for the CPU,
# and names that kernel; cdds runs in the environment the script was started with; and
# tools/bench_pendulum_zoo.sh says its anchor loads no OpenBLAS. A stand-in for the RLtools
# checkout (an example that links OpenBLAS and records its environment and core) and a stand-in
# cdds take the place of the real ones: nothing is timed. The variables are set here to
# OPENBLAS_CORETYPE=Prescott (SSE3: a kernel no current CPU picks by itself, which OpenBLAS's
# dynamic builds honour when asked) and OPENBLAS_L2_SIZE=512, for these scripts alone.
source "$(dirname "$0")/test_lib.sh"
if [ ! -f /usr/include/x86_64-linux-gnu/openblas-pthread/cblas.h ] && [ ! -f /usr/include/cblas.h ]; then
  echo "bench_anchors_test: skipped, no OpenBLAS (libopenblas-dev, tools/install-deps.sh)"
  exit 77
fi
log=$work/log

# The stand-in RLtools: its Pendulum example's path, an example printing what RLtools prints
# last ("Mean return: ...") and recording its environment and OpenBLAS's core.
example=rlt/src/rl/environments/pendulum/td3/cpu/standalone.cpp
mkdir -p rlt/include "$(dirname "$example")"
cat > "$example" <<'CPP'
#include <cstdio>
#include <cstdlib>
extern "C" char* openblas_get_corename();
static const char* env(const char* n) { const char* v = std::getenv(n); return v ? v : "unset"; }
int main() {
  const char* log = std::getenv("BENCH_ANCHORS_LOG");
  if (FILE* f = log ? std::fopen(log, "a") : nullptr) {
    std::fprintf(f, "rltools CORETYPE=%s L2=%s THREADS=%s core=%s\n", env("OPENBLAS_CORETYPE"),
                 env("OPENBLAS_L2_SIZE"), env("OPENBLAS_NUM_THREADS"), openblas_get_corename());
    std::fclose(f);
  }
  std::printf("Step: 20000/20000 Mean return: -142.5\n");
  std::system("sleep 0.05");  // long enough for /usr/bin/time's 10 ms to see (a ratio of 0 / 0 is no median)
}
CPP
# The core OpenBLAS picks here in an environment without the two variables.
g++ "$example" -lopenblas -o oracle
clean=$(env -u OPENBLAS_CORETYPE -u OPENBLAS_L2_SIZE BENCH_ANCHORS_LOG="$work/oracle.log" ./oracle > /dev/null &&
  sed -n 's/.* core=//p' "$work/oracle.log")
[ -n "$clean" ] || fail "no core from OpenBLAS in a clean environment"
[ "$clean" != Prescott ] || fail "this CPU's own OpenBLAS core is Prescott: the test cannot tell"

cat > cdds <<'SH'
#!/usr/bin/env bash
echo "cdds CORETYPE=${OPENBLAS_CORETYPE:-unset} L2=${OPENBLAS_L2_SIZE:-unset} $*" >> "$BENCH_ANCHORS_LOG"
echo "seed 1: steps 20000 updates 19900 time 1.5 s eval_mean -141.0 eval_std 80.0"
sleep 0.05
SH
chmod +x cdds

expect_rc "bench_rltools" 0 env OPENBLAS_CORETYPE=Prescott OPENBLAS_L2_SIZE=512 \
  BENCH_ANCHORS_LOG="$log" "$repo/tools/bench_rltools.sh" rlt --cdds "$work/cdds" --runs 2
out=$(cat "$work/out")
expect_eq "RLtools runs" 2 "$(grep -c '^rltools ' "$log")"
expect_eq "RLtools' environment" "rltools CORETYPE=unset L2=unset THREADS=1 core=$clean" \
  "$(grep '^rltools ' "$log" | sort -u)"
expect_eq "cdds runs" 2 "$(grep -c '^cdds ' "$log")"
expect_eq "cdds's environment" "cdds CORETYPE=Prescott L2=512" \
  "$(grep '^cdds ' "$log" | cut -d' ' -f1-3 | sort -u)"
expect_match "what was unset" \
  "^RLtools runs with OPENBLAS_CORETYPE and OPENBLAS_L2_SIZE unset \(here: OPENBLAS_CORETYPE=Prescott OPENBLAS_L2_SIZE=512\), cdds in this environment$" \
  "$out"
for r in 1 2; do
  expect_match "run $r's core" "^run $r: RLtools [0-9.]+ s \(return -142.5, OpenBLAS core $clean\)$" \
    "$(grep "^run $r: RLtools" <<< "$out")"
done
expect_match "the core beside the medians" "^RLtools' OpenBLAS core: $clean$" "$out"
expect_match "medians" "^median: RLtools [0-9.]+ s, cdds [0-9.]+ s: cdds is [0-9.]+x RLtools' speed$" \
  "$(tail -n 1 <<< "$out")"

# Started without the variables, the script says neither was set.
expect_rc "bench_rltools, clean" 0 env -u OPENBLAS_CORETYPE -u OPENBLAS_L2_SIZE \
  BENCH_ANCHORS_LOG="$log" "$repo/tools/bench_rltools.sh" rlt --cdds "$work/cdds" --runs 1
expect_match "neither set" "unset \(here: neither set\)" "$(cat "$work/out")"
expect_match "clean run's core" "OpenBLAS core $clean\)$" "$(cat "$work/out")"

# tools/bench_pendulum_zoo.sh: no OpenBLAS anchor; cdds keeps the environment it was given.
: > "$log"
expect_rc "bench_pendulum_zoo" 0 env OPENBLAS_CORETYPE=Prescott OPENBLAS_L2_SIZE=512 \
  BENCH_ANCHORS_LOG="$log" "$repo/tools/bench_pendulum_zoo.sh" "$work/cdds" 1
expect_match "zoo's first line" \
  "^anchor: the RL Zoo's published TD3 return \(-152 \+- 90\), not run here; no OpenBLAS is loaded \(cdds ran with OPENBLAS_CORETYPE=Prescott OPENBLAS_L2_SIZE=512\)$" \
  "$(head -n 1 "$work/out")"
expect_eq "zoo's cdds environment" "cdds CORETYPE=Prescott L2=512" "$(cut -d' ' -f1-3 "$log")"
echo "bench_anchors_test: ok"
