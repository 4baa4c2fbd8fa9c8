#!/usr/bin/env bash
# The PyTorch anchor's environment (issue 37): tools/bench_pytorch_td3.py, started with
# OPENBLAS_CORETYPE and OPENBLAS_L2_SIZE set, runs PyTorch's OpenBLAS with both unset (it starts
# itself again without them), so that OpenBLAS picks its kernel for the CPU, and names that
# kernel. OPENBLAS_CORETYPE=Prescott (SSE3) stands for a guard no current CPU would pick by
# itself. Two iterations of a tiny network: nothing is timed.
source "$(dirname "$0")/test_lib.sh"
py=/usr/bin/python3  # the script's interpreter (#!/usr/bin/python3), Debian's PyTorch's
if ! "$py" -c 'import torch' 2> /dev/null; then
  echo "bench_pytorch_anchor_test: skipped, no PyTorch (python3-torch, tools/install-deps.sh)"
  exit 77
fi
# The core OpenBLAS picks here in an environment without the two variables.
clean=$(env -u OPENBLAS_CORETYPE -u OPENBLAS_L2_SIZE "$py" -c '
import ctypes
f = ctypes.CDLL("libopenblas.so.0").openblas_get_corename
f.restype = ctypes.c_char_p
print(f().decode())')
[ -n "$clean" ] || fail "no core from OpenBLAS in a clean environment"
[ "$clean" != Prescott ] || fail "this CPU's own OpenBLAS core is Prescott: the test cannot tell"

args=(--preset small --hidden 16 --batch 8 --iters 2 --runs 1 --threads 1)
expect_rc "bench_pytorch_td3" 0 env OPENBLAS_CORETYPE=Prescott OPENBLAS_L2_SIZE=512 \
  "$repo/tools/bench_pytorch_td3.py" "${args[@]}"
out=$(cat "$work/out")
blas=$(grep '^  BLAS: ' <<< "$out") || fail "no BLAS line: $out"
expect_match "OpenBLAS's core" "^  BLAS: openblas [^;]*$clean" "$blas"
if grep -q Prescott <<< "$blas"; then fail "PyTorch's OpenBLAS ran the Prescott kernel: $blas"; fi
expect_match "what was unset" \
  "^  OPENBLAS_CORETYPE and OPENBLAS_L2_SIZE: unset \(were OPENBLAS_CORETYPE=Prescott OPENBLAS_L2_SIZE=512 when started\)$" \
  "$out"
expect_match "median" "^median: [0-9.]+ it/s$" "$(tail -n 1 <<< "$out")"

expect_rc "bench_pytorch_td3, clean" 0 env -u OPENBLAS_CORETYPE -u OPENBLAS_L2_SIZE \
  "$repo/tools/bench_pytorch_td3.py" "${args[@]}"
expect_match "neither set" "^  OPENBLAS_CORETYPE and OPENBLAS_L2_SIZE: unset \(neither was set\)$" \
  "$(cat "$work/out")"
echo "bench_pytorch_anchor_test: ok"
