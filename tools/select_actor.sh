#!/usr/bin/env bash
# Chooses a run's actor on a validation suite: evaluates every actor the run wrote (its snapshots,
# see checkpoint.snapshot_every, then best_actor.h5 and actor.h5) with `cdds eval` on worlds that
# are neither the evaluation's nor the training's, ranks them, and copies the winner to
# RUN/selected_actor.h5 (export it with `cdds export --run RUN --which selected`).
#
# Usage: tools/select_actor.sh RUN [--suite D] [--runs N] [--seed S] [--jobs N] [--cdds PATH]
#   --suite   scenario directory (default worlds/val)
#   --runs    evaluation runs per scenario (default 10); doors at their nominal width only
#   --seed    the evaluation's base seed (default 7; worlds/eval results use 1)
#   --jobs    actors evaluated at once, one thread each (default 2)
#   --cdds    the cdds executable (default build/cdds of this checkout)
#
# Outputs in RUN/select/: <actor>/ (cdds eval's outputs per actor; an actor already evaluated
# with the same settings is not evaluated again) and selection.csv: rank, actor, successes,
# collisions (runs, summed over the scenarios), jerk (rad/s^2, the mean over the scenarios of
# their mean jerkiness), then per scenario <s>_success, <s>_collisions, <s>_speed (m/s),
# <s>_jerk (rad/s^2). Ranked by successes (descending), collisions (ascending), jerk (ascending),
# then the later actor first. Exit code 0, or 2 on bad arguments or when no actor is evaluated.
set -euo pipefail

die() {
  echo "select_actor: error: $*" >&2
  exit 2
}

repo=$(cd "$(dirname "$0")/.." && pwd)
run="" suite=$repo/worlds/val runs=10 seed=7 jobs=2 cdds=$repo/build/cdds
[ -f "$repo/CMakeLists.txt" ] || cdds=$(cd "$repo/../.." && pwd)/bin/cdds  # installed: PREFIX/share/cdds/tools/
while [ $# -gt 0 ]; do
  case $1 in
    --suite | --runs | --seed | --jobs | --cdds)
      [ $# -ge 2 ] || die "$1 needs a value"
      case $1 in
        --suite) suite=$2 ;; --runs) runs=$2 ;; --seed) seed=$2 ;; --jobs) jobs=$2 ;;
        --cdds) cdds=$2 ;;
      esac
      shift 2 ;;
    -h | --help) sed -n '2,/^set -euo/p' "$0" | sed '$d;s/^# \{0,1\}//'; exit 0 ;;
    -*) die "unknown option '$1'" ;;
    *) [ -z "$run" ] || die "one run directory only"; run=$1; shift ;;
  esac
done
[ -n "$run" ] || die "usage: tools/select_actor.sh RUN [--suite D] [--runs N] [--jobs N]"
[ -f "$run/config.yaml" ] || die "$run: not a run directory (no config.yaml)"
for n in runs jobs; do
  [[ ${!n} =~ ^[1-9][0-9]*$ ]] || die "--$n '${!n}': expected a positive integer"
done
[[ $seed =~ ^[0-9]+$ ]] || die "--seed '$seed': expected a non-negative integer"
[ -x "$cdds" ] || die "no cdds executable at $cdds (build it, or pass --cdds)"
[ -d "$suite" ] || die "--suite $suite: not a directory"
command -v parallel > /dev/null || die "GNU parallel is not installed (tools/install-deps.sh)"

# The candidates, in training order: snapshots by step, then the best and the final actor.
actors=()
[ -d "$run/snapshots" ] && while IFS= read -r f; do actors+=("$f"); done < <(
  find "$run/snapshots" -maxdepth 1 -name 'actor_*.h5' | sort)
for f in best_actor.h5 actor.h5; do [ -f "$run/$f" ] && actors+=("$run/$f"); done
[ ${#actors[@]} -gt 0 ] || die "$run: no actor to choose from (no snapshots, best_actor.h5 or actor.h5)"

mkdir -p "$run/select"
# shellcheck source=sweep/eval_once.sh
source "$repo/tools/sweep/eval_once.sh"
evaluate_one() {  # ACTOR RUN SUITE RUNS SEED CDDS
  local out
  out=$2/select/$(basename "$1" .h5)
  eval_once "$out" "suite=$3 runs=$4 seed=$5" \
    "$6" eval --controllers cdds --policy "$1" --suite "$3" --runs "$4" --seed "$5" \
    --set eval.door_sweep=false --threads 1 --out "$out"
}
export -f evaluate_one
printf '%s\n' "${actors[@]}" |
  parallel --will-cite --jobs "$jobs" --halt never \
    evaluate_one {} "$run" "$suite" "$runs" "$seed" "$cdds" ||
  echo "select_actor: some evaluations failed (see $run/select/<actor>/eval.log)" >&2

rows=$(mktemp)
trap 'rm -f "$rows"' EXIT
header=""
order=0
for actor in "${actors[@]}"; do
  name=$(basename "$actor" .h5)
  order=$((order + 1))
  results=$run/select/$name/results.csv
  [ -f "$results" ] && [ -f "$run/select/$name/settings" ] || continue
  line=$(awk -f "$repo/tools/sweep/eval_row.awk" "$results")
  [ -n "$header" ] || header=${line%%$'\t'*}
  printf '%s,%s,%s\n' "$order" "$name" "${line#*$'\t'}" >> "$rows"
done
[ -s "$rows" ] || die "$run: no actor was evaluated (see $run/select/<actor>/eval.log)"

board=$run/select/selection.csv
{
  echo "rank,actor,successes,collisions,jerk${header}"
  sort -t, -k3,3nr -k4,4n -k5,5n -k1,1nr "$rows" | cut -d, -f2- | awk '{ print NR "," $0 }'
} > "$board.tmp"
mv "$board.tmp" "$board"
winner=$(sed -n 2p "$board" | cut -d, -f2)
case $winner in
  actor | best_actor) src=$run/$winner.h5 ;;
  *) src=$run/snapshots/$winner.h5 ;;
esac
cp "$src" "$run/selected_actor.h5.tmp"
mv "$run/selected_actor.h5.tmp" "$run/selected_actor.h5"
echo "select_actor: $(($(wc -l < "$board") - 1)) actors evaluated on $suite ($runs runs per scenario); $board"
head -n 6 "$board" | cut -d, -f1-5
echo "selected: $winner -> $run/selected_actor.h5"
