#!/usr/bin/env bash
# The leaderboard of a sweep: every trial's summary.json into DIR/leaderboard.csv, sorted by the
# objective (mean return of the last 10 training episodes, higher is better), and the top 5.
#
# Usage: tools/sweep_report.sh DIR [--top N]
#
# leaderboard.csv columns: rank (empty for trials not ok), trial, status, objective, the final
# evaluation figures (return_mean, return_std, collision_rate, dev_v, dev_omega, eval_episodes),
# best_eval_return, episodes, env_steps, wall_time_s, one column per swept key (the trial's
# override), error. Rows: trials with status "ok" by objective (descending; a null objective
# last), then every other trial in id order: "failed" (cdds exited 1 or 2 without a summary),
# "diverged", "interrupted" (a checkpoint to resume), "pruned" (stopped by an Optuna pruner),
# "unfinished" (started, no summary yet),
# "pending" (not started), each with its error from trials/<id>/failed.
set -euo pipefail

die() {
  echo "sweep_report: error: $*" >&2
  exit 2
}

dir="" top=5
while [ $# -gt 0 ]; do
  case $1 in
    --top) [ $# -ge 2 ] || die "--top needs a value"; top=$2; shift 2 ;;
    -h | --help) sed -n '2,/^set -euo/p' "$0" | sed '$d;s/^# \{0,1\}//'; exit 0 ;;
    -*) die "unknown option '$1'" ;;
    *) [ -z "$dir" ] || die "one sweep directory only"; dir=$1; shift ;;
  esac
done
[ -n "$dir" ] || die "usage: tools/sweep_report.sh DIR [--top N]"
[[ $top =~ ^[0-9]+$ ]] || die "--top '$top': expected a non-negative integer"
[ -f "$dir/jobs.txt" ] || die "$dir/jobs.txt: not a sweep directory (run tools/sweep.sh first)"
command -v jq > /dev/null || die "jq is not installed (tools/install-deps.sh)"

# The figures of one summary.json, tab-separated (null = empty), in the leaderboard's order.
summary_fields='[.status, .objective, .final_eval.return_mean, .final_eval.return_std,
  .final_eval.collision_rate, .final_eval.dev_v, .final_eval.dev_omega, .final_eval.episodes,
  .best_eval_return, .episodes, .env_steps, .wall_time_s]
  | map(if . == null then "" else tostring end) | @tsv'
n_figures=11

rows=$(mktemp)
trap 'rm -f "$rows" "$rows.sorted"' EXIT
keys=""
while IFS=$'\t' read -r id overrides; do
  [ -n "$id" ] || continue
  trial=$dir/trials/$id
  if [ -z "$keys" ]; then
    keys=$(printf '%s\n' $overrides | sed 's/=.*//' | paste -sd' ' -)
  fi
  values=$(printf '%s\n' $overrides | sed 's/^[^=]*=//' | paste -sd$'\t' -)
  error=""
  [ -f "$trial/failed" ] && error=$(sed -n 's/^error: //p' "$trial/failed" | tr '\t' ' ')
  figures=""
  if [ -f "$trial/summary.json" ]; then
    figures=$(jq -r "$summary_fields" "$trial/summary.json" 2> /dev/null) ||
      { figures=""; error="unreadable summary.json${error:+; $error}"; }
  fi
  if [ -n "$figures" ]; then
    status=${figures%%$'\t'*}
    figures=${figures#*$'\t'}
  else
    figures=$(printf '\t%.0s' $(seq 2 $n_figures))
    if [ -f "$trial/failed" ]; then
      status=failed
    elif [ -d "$trial" ]; then
      status=unfinished
    else
      status=pending
    fi
  fi
  # A trial an Optuna pruner stopped (its summary says interrupted).
  if [ -f "$trial/pruned" ] && [ "$status" != ok ]; then
    status=pruned
    error=$(head -n 1 "$trial/pruned")
  fi
  objective=${figures%%$'\t'*}
  # Sort keys: group (0 ok with an objective, 1 ok without, 2 the rest), objective, id.
  if [ "$status" = ok ] && [ -n "$objective" ]; then
    group=0 sort_objective=$objective
  elif [ "$status" = ok ]; then
    group=1 sort_objective=0
  else
    group=2 sort_objective=0
  fi
  printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\n' "$group" "$sort_objective" "$id" "$status" "$figures" \
    "$values" "$error" >> "$rows"
done < "$dir/jobs.txt"

LC_ALL=C sort -t $'\t' -k1,1n -k2,2gr -k3,3 "$rows" > "$rows.sorted"

header="rank,trial,status,objective,return_mean,return_std,collision_rate,dev_v,dev_omega"
header="$header,eval_episodes,best_eval_return,episodes,env_steps,wall_time_s"
[ -z "$keys" ] || header="$header,$(printf '%s' "$keys" | tr ' ' ',')"
header="$header,error"

awk -F'\t' -v header="$header" '
  function csv(s) {
    if (s ~ /[",\n]/) { gsub(/"/, "\"\"", s); return "\"" s "\"" }
    return s
  }
  BEGIN { print header }
  {
    rank = ($1 < 2) ? ++n : ""
    line = rank
    for (i = 3; i <= NF; i++) line = line "," csv($i)
    print line
  }' "$rows.sorted" > "$dir/leaderboard.csv.tmp"
mv "$dir/leaderboard.csv.tmp" "$dir/leaderboard.csv"

total=$(wc -l < "$rows.sorted")
n_ok=$(awk -F'\t' '$1 < 2' "$rows.sorted" | wc -l)
echo "sweep_report: $total trials, $n_ok ok; $dir/leaderboard.csv"
# The trials' learning curves on one page, in leaderboard order (cdds plot; CDDS or build/cdds,
# or PREFIX/bin/cdds when installed in PREFIX/share/cdds/tools/).
repo=$(cd "$(dirname "$0")/.." && pwd)
cdds_bin=$repo/build/cdds
[ -f "$repo/CMakeLists.txt" ] || cdds_bin=$(cd "$repo/../.." && pwd)/bin/cdds
cdds_bin=${CDDS:-$cdds_bin}
plotted=()
while IFS=$'\t' read -r _ _ id _; do
  [ -f "$dir/trials/$id/metrics.csv" ] && plotted+=("$dir/trials/$id")
done < "$rows.sorted"
if [ -x "$cdds_bin" ] && [ ${#plotted[@]} -gt 0 ]; then
  if "$cdds_bin" plot "${plotted[@]}" --out "$dir" --title "Sweep $(basename "$dir")" > /dev/null; then
    echo "sweep_report: learning curves of ${#plotted[@]} trials: $dir/curves.html"
  fi
fi
[ "$top" -gt 0 ] && [ "$n_ok" -gt 0 ] || exit 0
echo "top $((n_ok < top ? n_ok : top)) by objective (mean return of the last 10 episodes):"
awk -F'\t' -v top="$top" -v keys="$keys" -v nf="$n_figures" '
  BEGIN {
    nk = split(keys, key, " ")
    printf "%4s  %-6s %12s %12s %10s  %s\n", "rank", "trial", "objective", "eval_return",
      "collisions", "overrides"
  }
  $1 < 2 && ++n <= top {
    over = ""
    for (k = 1; k <= nk; k++) over = over (k > 1 ? " " : "") key[k] "=" $(4 + nf + k)
    printf "%4d  %-6s %12s %12s %10s  %s\n", n, $3, $5, $6, $8, over
  }' "$rows.sorted"
