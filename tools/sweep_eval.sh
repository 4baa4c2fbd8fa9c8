#!/usr/bin/env bash
# Judges the trials of a sweep by the evaluation suite rather than by the training objective:
# exports each finished trial's actor, runs `cdds eval` on it (the cdds controller only; the
# baselines do not depend on the trial) and ranks the trials in DIR/eval_leaderboard.csv
# (DIR/eval_leaderboard_best.csv with --which best).
#
# Usage: tools/sweep_eval.sh DIR [--which latest|best] [--runs N] [--jobs N] [--top N]
#                            [--suite D] [--widths a:b:step] [--cdds PATH]
#   --which   the actor to export (default latest)
#   --runs    evaluation runs per scenario and door width (default 10)
#   --jobs    trials evaluated at once, one thread each (default 1)
#   --top     rows printed (default 5)
#   --suite   scenario directory (default worlds/eval)
#   --widths  door-width sweep (default 0.81:0.81:0.05: the nominal door only)
#   --cdds    the cdds executable (default build/cdds of this checkout)
#
# Each trial's evaluation goes to DIR/trials/<id>/eval_<which>/ (cdds eval's outputs, actor.h5);
# a trial already evaluated with the same settings is not evaluated again. eval_leaderboard.csv
# columns: rank, trial, successes and collisions (runs, summed over every scenario at its
# nominal door width), jerk (rad/s^2, the mean over scenarios of their mean jerkiness), then per
# scenario <scenario>_success, <scenario>_collisions (runs), <scenario>_speed (m/s),
# <scenario>_jerk (rad/s^2), then one column per swept key. Ranked by successes (descending),
# then collisions (ascending), then jerk (ascending). Trials not "ok" are left out.
set -euo pipefail

die() {
  echo "sweep_eval: error: $*" >&2
  exit 2
}

repo=$(cd "$(dirname "$0")/.." && pwd)
dir="" which=latest runs=10 jobs=1 top=5 suite=$repo/worlds/eval widths=0.81:0.81:0.05
cdds=$repo/build/cdds
[ -f "$repo/CMakeLists.txt" ] || cdds=$(cd "$repo/../.." && pwd)/bin/cdds  # installed: PREFIX/share/cdds/tools/
while [ $# -gt 0 ]; do
  case $1 in
    --which | --runs | --jobs | --top | --suite | --widths | --cdds)
      [ $# -ge 2 ] || die "$1 needs a value"
      case $1 in
        --which) which=$2 ;; --runs) runs=$2 ;; --jobs) jobs=$2 ;; --top) top=$2 ;;
        --suite) suite=$2 ;; --widths) widths=$2 ;; --cdds) cdds=$2 ;;
      esac
      shift 2 ;;
    -h | --help) sed -n '2,/^set -euo/p' "$0" | sed '$d;s/^# \{0,1\}//'; exit 0 ;;
    -*) die "unknown option '$1'" ;;
    *) [ -z "$dir" ] || die "one sweep directory only"; dir=$1; shift ;;
  esac
done
[ -n "$dir" ] || die "usage: tools/sweep_eval.sh DIR [--which latest|best] [--runs N] [--jobs N]"
[ -f "$dir/jobs.txt" ] || die "$dir/jobs.txt: not a sweep directory (run tools/sweep.sh first)"
case $which in latest | best) ;; *) die "--which '$which': expected latest or best" ;; esac
for n in runs jobs; do
  [[ ${!n} =~ ^[1-9][0-9]*$ ]] || die "--$n '${!n}': expected a positive integer"
done
[[ $top =~ ^[0-9]+$ ]] || die "--top '$top': expected a non-negative integer"
[ -x "$cdds" ] || die "no cdds executable at $cdds (build it, or pass --cdds)"
[ -d "$suite" ] || die "--suite $suite: not a directory"
command -v jq > /dev/null || die "jq is not installed (tools/install-deps.sh)"
command -v parallel > /dev/null || die "GNU parallel is not installed (tools/install-deps.sh)"

# The trials to evaluate: status "ok" in their summary.json.
ok=()
while IFS=$'\t' read -r id _; do
  [ -n "$id" ] || continue
  s=$dir/trials/$id/summary.json
  [ -f "$s" ] && [ "$(jq -r .status "$s" 2> /dev/null)" = ok ] && ok+=("$id")
done < "$dir/jobs.txt"
[ ${#ok[@]} -gt 0 ] || die "$dir: no finished trial (status ok) to evaluate"

# One trial: export, then evaluate, unless done with these settings already.
# shellcheck source=sweep/eval_once.sh
source "$repo/tools/sweep/eval_once.sh"
export_and_evaluate() {  # TRIAL WHICH RUNS SUITE WIDTHS CDDS OUT
  "$6" export --run "$1" --which "$2" --out "$7/actor.h5" &&
    "$6" eval --controllers cdds --policy "$7/actor.h5" --suite "$4" --runs "$3" \
      --widths "$5" --threads 1 --out "$7"
}
evaluate_one() {
  eval_once "$1/eval_$2" "which=$2 runs=$3 suite=$4 widths=$5" \
    export_and_evaluate "$@" "$1/eval_$2"
}
export -f export_and_evaluate evaluate_one
printf "$dir/trials/%s\n" "${ok[@]}" |
  parallel --will-cite --jobs "$jobs" --halt never \
    evaluate_one {} "$which" "$runs" "$suite" "$widths" "$cdds" ||
  echo "sweep_eval: some evaluations failed (see trials/<id>/eval_$which/eval.log)" >&2

# The leaderboard: one row per evaluated trial.
rows=$(mktemp)
trap 'rm -f "$rows"' EXIT
header=""
keys=""
while IFS=$'\t' read -r id overrides; do
  results=$dir/trials/$id/eval_$which/results.csv
  [ -f "$results" ] && [ -f "$dir/trials/$id/eval_$which/settings" ] || continue
  [ -n "$keys" ] || keys=$(printf '%s\n' $overrides | sed 's/=.*//' | paste -sd, -)
  values=$(printf '%s\n' $overrides | sed 's/^[^=]*=//' | paste -sd, -)
  line=$(awk -f "$repo/tools/sweep/eval_row.awk" "$results")
  [ -n "$header" ] || header=${line%%$'\t'*}
  printf '%s,%s%s\n' "$id" "${line#*$'\t'}" "${values:+,$values}" >> "$rows"
done < "$dir/jobs.txt"

board=$dir/eval_leaderboard.csv  # the latest actors; the best ones rank in their own file
[ "$which" = latest ] || board=$dir/eval_leaderboard_$which.csv
{
  echo "rank,trial,successes,collisions,jerk${header}${keys:+,$keys}"
  sort -t, -k2,2nr -k3,3n -k4,4n "$rows" | awk '{ print NR "," $0 }'
} > "$board.tmp"
mv "$board.tmp" "$board"
echo "sweep_eval: $(($(wc -l < "$board") - 1)) trials evaluated ($which actor, $runs runs per scenario); $board"
head -n $((top + 1)) "$board" | cut -d, -f1-4
