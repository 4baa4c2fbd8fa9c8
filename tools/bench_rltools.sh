#!/usr/bin/env bash
# The side-by-side anchor of issue 27 (docs/td3.md, "RLtools side by side"): RLtools' own
# Pendulum TD3 example against `cdds bench pendulum` with the same settings, one thread each,
# alternating on one machine, medians of wall time and their ratio.
#
# usage: tools/bench_rltools.sh RLTOOLS_DIR [--cdds BIN] [--runs N] [--march ARCH]
#                               [--products ordered|eigen]
#   RLTOOLS_DIR  a checkout of github.com/rl-tools/rl-tools (its include/ and src/ are read,
#                nothing of it enters cdds); the example is built into a temporary directory
#                with -Ofast -march=ARCH (default x86-64-v3) and Debian's OpenBLAS, as its
#                README recommends, and run with OPENBLAS_NUM_THREADS=1 and without
#                OPENBLAS_CORETYPE and OPENBLAS_L2_SIZE (some machines set them as a guard for old
#                OpenBLAS builds; OPENBLAS_CORETYPE=Haswell holds it to AVX2 kernels on an
#                AVX-512 CPU), so that OpenBLAS picks its kernel for the CPU; OPENBLAS_VERBOSE=2
#                makes it name that kernel ("Core: ..."), printed beside each run's time. cdds
#                runs in the environment the script was started with.
#   --cdds       the cdds binary (default build/cdds)
#   --runs       runs of each (default 5)
#   --products   cdds's networks.products (default ordered, docs/td3.md "Ordered products")
# The settings, RLtools' TD3 loop defaults: 20,000 steps, 64-64 ReLU networks, batch 100,
# 100 uniform warm-up steps, gamma 0.99, Adam lr 1e-3, exploration sigma 0.1, target noise 0.2
# clipped at 0.5, policy delay 2, tau 0.005, a replay buffer of 20,000, 10 deterministic
# evaluation episodes every 1,000 steps.
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
[ $# -ge 1 ] || { echo "usage: tools/bench_rltools.sh RLTOOLS_DIR [--cdds BIN] [--runs N] [--march ARCH] [--products ordered|eigen]" >&2; exit 2; }
rlt="$1"; shift
cdds="$here/build/cdds" runs=5 march=x86-64-v3 products=ordered
while [ $# -gt 0 ]; do
  case "$1" in
    --cdds) cdds="$2"; shift 2 ;;
    --runs) runs="$2"; shift 2 ;;
    --march) march="$2"; shift 2 ;;
    --products) products="$2"; shift 2 ;;
    *) echo "bench_rltools.sh: unknown argument $1" >&2; exit 2 ;;
  esac
done
example="$rlt/src/rl/environments/pendulum/td3/cpu/standalone.cpp"
[ -f "$example" ] || { echo "bench_rltools.sh: $example: not found (RLTOOLS_DIR must be a checkout of rl-tools/rl-tools)" >&2; exit 2; }
case "$products" in ordered | eigen) ;; *) echo "bench_rltools.sh: --products: ordered or eigen, not $products" >&2; exit 2 ;; esac
[ -x "$cdds" ] || { echo "bench_rltools.sh: $cdds: no cdds binary" >&2; exit 2; }
[ -f /usr/include/x86_64-linux-gnu/openblas-pthread/cblas.h ] || [ -f /usr/include/cblas.h ] ||
  { echo "bench_rltools.sh: OpenBLAS headers missing (apt-get install libopenblas-dev)" >&2; exit 2; }

tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
g++ -I "$rlt/include" "$example" -lopenblas -DRL_TOOLS_BACKEND_ENABLE_OPENBLAS -std=c++17 \
  -Ofast -march="$march" -o "$tmp/pendulum_td3"
cat > "$tmp/cdds.yaml" <<YAML
seed: 1
env: {type: pendulum}
networks:
  preset: small
  products: $products
  actor: {hidden: [64, 64]}
  critic: {hidden: [64, 64], action_layer: 0, action_input: concat}
td3: {gamma: 0.99, actor_lr: 1.0e-3, critic_lr: 1.0e-3, batch_size: 100}
train:
  schedule: per_step
  start_steps: 100
  warmup: 100
  exploration: {sigma_start: 0.1, sigma_end: 0.1}
  total_steps: 20000
  total_episodes: 0
  buffer_capacity: 20000
  threads: 1
evaluation: {every: 5, episodes: 10, final_episodes: 10}
checkpoint: {every: 0}
YAML

wall() { /usr/bin/time -f %e -o "$tmp/t" "$@" > "$tmp/out" 2>&1 || { cat "$tmp/out" >&2; exit 1; }; cat "$tmp/t"; }
median() { sort -g | awk '{a[NR]=$1} END {print (NR % 2) ? a[(NR+1)/2] : (a[NR/2]+a[NR/2+1])/2}'; }
echo "CPU: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ //'), load $(cut -d' ' -f1 /proc/loadavg)"
guards=""
for v in OPENBLAS_CORETYPE OPENBLAS_L2_SIZE; do [ -z "${!v+x}" ] || guards+=" $v=${!v}"; done
echo "RLtools runs with OPENBLAS_CORETYPE and OPENBLAS_L2_SIZE unset (here:${guards:- neither set}), cdds in this environment"
: > "$tmp/rlt"; : > "$tmp/cdds"; : > "$tmp/ret"; : > "$tmp/core"
for r in $(seq "$runs"); do
  t=$(wall env -u OPENBLAS_CORETYPE -u OPENBLAS_L2_SIZE OPENBLAS_NUM_THREADS=1 OPENBLAS_VERBOSE=2 \
    "$tmp/pendulum_td3"); echo "$t" >> "$tmp/rlt"
  ret=$(grep -o 'Mean return: [-0-9.]*' "$tmp/out" | tail -1 | cut -d' ' -f3)
  core=$(grep -o 'Core: [A-Za-z0-9_]*' "$tmp/out" | head -1 | cut -d' ' -f2)
  core=${core:-unknown}; echo "$core" >> "$tmp/core"
  echo "run $r: RLtools $t s (return $ret, OpenBLAS core $core)"
  t=$(OMP_NUM_THREADS=1 wall "$cdds" bench pendulum --config "$tmp/cdds.yaml" --seed "$r"); echo "$t" >> "$tmp/cdds"
  ret=$(grep -o 'eval_mean [-0-9.]*' "$tmp/out" | tail -1 | cut -d' ' -f2)
  echo "run $r: cdds    $t s (seed $r, return $ret)"; echo "$ret" >> "$tmp/ret"
done
a=$(median < "$tmp/rlt") b=$(median < "$tmp/cdds")
echo "cdds mean return over seeds 1-$runs: $(grep -h . "$tmp/ret" | awk '{s+=$1} END {printf "%.1f", s/NR}')"
echo "RLtools' OpenBLAS core: $(sort -u "$tmp/core" | paste -sd, -)"
echo "median: RLtools $a s, cdds $b s: cdds is $(awk -v a="$a" -v b="$b" 'BEGIN {if (b > 0) printf "%.2f", a / b; else printf "(too fast to time)"}')x RLtools' speed"
