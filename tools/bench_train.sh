#!/usr/bin/env bash
# Times a short version of a training run and projects the full run's wall time: `cdds train`
# of the config for --steps environment steps, --runs times, each in a fresh directory. Per run
# it reports the wall time and the rate in the second half of its steps (past start_steps and
# the warm-up, where every step is an environment step plus an update); then the median rate
# and the projected wall time of the config's train.total_steps at that rate:
# the short runs' median wall time + (total_steps - their steps) / median rate.
# The projection leaves out what grows with the run: checkpoints write the whole replay buffer
# (docs/td3.md has a full run against its projection).
#
# Usage: tools/bench_train.sh [--config FILE] [--steps N] [--runs N] [--threads N] [--seed S]
#                             [--total N] [--set key=value ...] [--cdds PATH] [--keep DIR]
#   --config   training config (default configs/default.yaml)
#   --steps    environment steps of each short run (default 30000)
#   --runs     short runs (default 3; the summary is their median)
#   --threads  cdds train --threads (default 0: the config's train.threads)
#   --seed     the runs' seed (default 1)
#   --total    steps of the full run to project (default the config's train.total_steps)
#   --set      passed to cdds train (repeatable), e.g. --set td3.batch_size=256
#   --cdds     the cdds executable (default build/cdds of this checkout)
#   --keep     keep the run directories in DIR (default: a temporary directory, removed)
#
# The last line is "median: R env steps/s; projected S s (M min) for T steps". Exit code 0, 1
# when a training fails, 2 on bad arguments.
set -euo pipefail

die() {
  echo "bench_train: error: $*" >&2
  exit 2
}

repo=$(cd "$(dirname "$0")/.." && pwd)
config=$repo/configs/default.yaml steps=30000 runs=3 threads=0 seed=1 total="" cdds=$repo/build/cdds
keep="" sets=()
while [ $# -gt 0 ]; do
  case $1 in
    --config | --steps | --runs | --threads | --seed | --total | --set | --cdds | --keep)
      [ $# -ge 2 ] || die "$1 needs a value"
      case $1 in
        --config) config=$2 ;; --steps) steps=$2 ;; --runs) runs=$2 ;; --threads) threads=$2 ;;
        --seed) seed=$2 ;; --total) total=$2 ;; --set) sets+=(--set "$2") ;; --cdds) cdds=$2 ;;
        --keep) keep=$2 ;;
      esac
      shift 2 ;;
    -h | --help) sed -n '2,/^set -euo/p' "$0" | sed '$d;s/^# \{0,1\}//'; exit 0 ;;
    *) die "unknown argument '$1' (see --help)" ;;
  esac
done
for n in steps runs; do
  [[ ${!n} =~ ^[1-9][0-9]*$ ]] || die "--$n '${!n}': expected a positive integer"
done
[[ $threads =~ ^[0-9]+$ ]] || die "--threads '$threads': expected a non-negative integer"
[[ $seed =~ ^[0-9]+$ ]] || die "--seed '$seed': expected a non-negative integer"
[ -f "$config" ] || die "--config $config: no such file"
[ -x "$cdds" ] || die "no cdds executable at $cdds (build it, or pass --cdds)"
command -v jq > /dev/null || die "jq is not installed (tools/install-deps.sh)"

# The full run's length: --total, else the last train.total_steps given with --set, else the
# config's own (the first "total_steps: N" in the file).
if [ -z "$total" ]; then
  for ((i = 1; i < ${#sets[@]}; i += 2)); do
    case ${sets[i]} in train.total_steps=*) total=${sets[i]#train.total_steps=} ;; esac
  done
fi
if [ -z "$total" ]; then
  total=$(grep -oE '^[^#]*\btotal_steps: *[0-9]+' "$config" | grep -oE '[0-9]+$' | head -n 1) ||
    die "$config: no train.total_steps found; give --total N"
fi
[ "$total" != 0 ] || die "$config: train.total_steps is 0 (the run ends by episodes); give --total N"
[[ $total =~ ^[1-9][0-9]*$ ]] || die "--total '$total': expected a positive integer"
[ "$total" -ge "$steps" ] || die "--steps $steps is more than the full run's $total steps"

if [ -n "$keep" ]; then
  mkdir -p "$keep" || die "--keep $keep: cannot create the directory"
  work=$keep
else
  work=$(mktemp -d "${TMPDIR:-/tmp}/cdds_bench_train.XXXXXX")
  trap 'rm -rf "$work"' EXIT
fi

[ "$threads" = 0 ] && shown="the config's" || shown=$threads
echo "config $config, $steps of its $total steps per run, threads: $shown, seed $seed, $runs runs"
rates=() walls=() counts=()
for ((r = 1; r <= runs; r++)); do
  dir=$work/run$r
  rm -rf "$dir"
  "$cdds" train --config "$config" --seed "$seed" --threads "$threads" --out "$dir" "${sets[@]}" \
    --set "train.total_steps=$steps" > "$dir.log" 2>&1 || {
    echo "bench_train: error: run $r failed (log: $dir.log):" >&2
    tail -n 3 "$dir.log" >&2
    exit 1
  }
  wall=$(jq -r .wall_time_s "$dir/summary.json")
  done_steps=$(jq -r .env_steps "$dir/summary.json")
  # The rate between the first episode ending past half the steps and the last episode.
  rate=$(awk -F, -v half=$((steps / 2)) '
    NR == 1 { for (i = 1; i <= NF; i++) col[$i] = i; next }
    $(col["env_steps"]) >= half && n0 == "" { n0 = $(col["env_steps"]); t0 = $(col["wall_time"]) }
    { n1 = $(col["env_steps"]); t1 = $(col["wall_time"]) }
    END { if (n0 == "" || n1 <= n0 || t1 <= t0) exit 1; printf "%.1f", (n1 - n0) / (t1 - t0) }' \
    "$dir/metrics.csv") || {
    echo "bench_train: error: run $r: too few episodes in $dir/metrics.csv to time; raise --steps" >&2
    exit 1
  }
  printf 'run %d: %s env steps in %.1f s; second half %s env steps/s\n' "$r" "$done_steps" "$wall" "$rate"
  rates+=("$rate") walls+=("$wall") counts+=("$done_steps")
done

median() {
  printf '%s\n' "$@" | sort -g | awk '{ v[NR] = $1 }
    END { if (NR % 2) print v[(NR + 1) / 2]; else printf "%.1f", (v[NR / 2] + v[NR / 2 + 1]) / 2 }'
}
rate=$(median "${rates[@]}")
awk -v w="$(median "${walls[@]}")" -v n="$(median "${counts[@]}")" -v t="$total" -v r="$rate" 'BEGIN {
  s = w + (t - n) / r
  printf "median: %s env steps/s; projected %.0f s (%.1f min) for %d steps\n", r, s, s / 60, t }'
