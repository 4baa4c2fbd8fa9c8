#!/usr/bin/env bash
# Checks that exported actors stay collision-free under other deployment settings than their own:
# each ACTOR.h5 is evaluated as it is, with its output filter off, alone (arbitration off: the
# actor's command at every range) and with the user's share of the command reaching down to
# contact (arbitration 0:1.5, the default's since the seventh pass); `cdds export --actor` makes
# the variants. On the evaluation suite, the validation suite and the stress suite (worlds/stress:
# boxes and starts drawn anew for every run, none of them seen before), with the footprint guard
# of the actor (give actors exported with a guard). docs/training.md, "Seventh pass", has the
# results for the shipped policy and two more seeds, "Fourteenth pass" those of worlds/stress.
#
# Usage: tools/guard_stress.sh OUT ACTOR.h5 [ACTOR.h5 ...] [--runs N] [--val-runs N]
#                              [--stress-runs N] [--seed S] [--cdds PATH]
#   --runs         runs per scenario of worlds/eval, doors at their nominal width only (default 50)
#   --val-runs     runs per scenario of worlds/val (default 20)
#   --stress-runs  runs per scenario of worlds/stress, each in its own draw of boxes (default 50)
#   --seed         the validation and stress runs' base seed (default 11; worlds/eval uses cdds
#                  eval's 1)
#   --cdds      the cdds executable (default build/cdds of this checkout)
#
# Outputs in OUT/: actors/<name>[_nofilter|_alone|_arb0].h5 (the variants; <name> is the file's name,
# lower-cased, other characters than letters and digits as _), eval/, val/ and stress/ (cdds eval's
# outputs) and stress.csv: suite, actor, runs, successes, collisions (one row per suite and
# variant); the table is printed too. Exit code 0 when no run collided, 1 when one did, 2 on bad
# arguments.
set -euo pipefail

die() {
  echo "guard_stress: error: $*" >&2
  exit 2
}

repo=$(cd "$(dirname "$0")/.." && pwd)
out="" actors=() runs=50 val_runs=20 stress_runs=50 seed=11 cdds=$repo/build/cdds
[ -f "$repo/CMakeLists.txt" ] || cdds=$(cd "$repo/../.." && pwd)/bin/cdds  # installed: PREFIX/share/cdds/tools/
while [ $# -gt 0 ]; do
  case $1 in
    --runs | --val-runs | --stress-runs | --seed | --cdds)
      [ $# -ge 2 ] || die "$1 needs a value"
      case $1 in
        --runs) runs=$2 ;; --val-runs) val_runs=$2 ;; --stress-runs) stress_runs=$2 ;;
        --seed) seed=$2 ;; --cdds) cdds=$2 ;;
      esac
      shift 2 ;;
    -h | --help) sed -n '2,/^set -euo/p' "$0" | sed '$d;s/^# \{0,1\}//'; exit 0 ;;
    -*) die "unknown option '$1'" ;;
    *) if [ -z "$out" ]; then out=$1; else actors+=("$1"); fi; shift ;;
  esac
done
[ -n "$out" ] || die "no output directory (usage: tools/guard_stress.sh OUT ACTOR.h5 ...)"
[ ${#actors[@]} -gt 0 ] || die "no actor given (usage: tools/guard_stress.sh OUT ACTOR.h5 ...)"
for n in "$runs" "$val_runs" "$stress_runs" "$seed"; do
  [[ $n =~ ^[0-9]+$ ]] ||
    die "--runs, --val-runs, --stress-runs, --seed: expected a non-negative integer, got '$n'"
done
[ "$runs" -gt 0 ] && [ "$val_runs" -gt 0 ] && [ "$stress_runs" -gt 0 ] ||
  die "--runs, --val-runs, --stress-runs: expected a positive integer"
[ -x "$cdds" ] || die "--cdds: $cdds is not an executable (build first: tools/build.sh)"

mkdir -p "$out/actors"
names=() policies=()
for actor in "${actors[@]}"; do
  [ -f "$actor" ] || die "$actor: no such file"
  base=$(basename "$actor" .h5 | tr 'A-Z' 'a-z' | sed 's/[^a-z0-9]/_/g')
  for name in "${names[@]}"; do
    [ "$name" != "$base" ] || die "$actor: two actors named '$base'; rename one"
  done
  names+=("$base")
  cp "$actor" "$out/actors/$base.h5"
  "$cdds" export --actor "$actor" --output-filter 0 --out "$out/actors/${base}_nofilter.h5" \
    > /dev/null || die "$actor: cannot make its variants (is it an exported actor?)"
  "$cdds" export --actor "$actor" --arbitration off --out "$out/actors/${base}_alone.h5" > /dev/null
  "$cdds" export --actor "$actor" --arbitration 0:1.5 --out "$out/actors/${base}_arb0.h5" > /dev/null
  for v in "$base" "${base}_nofilter" "${base}_alone" "${base}_arb0"; do policies+=("$v"); done
done
controllers=$(IFS=,; echo "${policies[*]}")
args=()
for p in "${policies[@]}"; do args+=(--policy "$p=$out/actors/$p.h5"); done

"$cdds" eval --suite "$repo/worlds/eval" --runs "$runs" --controllers "$controllers" "${args[@]}" \
  --set eval.door_sweep=false --out "$out/eval" > /dev/null
"$cdds" eval --suite "$repo/worlds/val" --runs "$val_runs" --seed "$seed" \
  --controllers "$controllers" "${args[@]}" --set eval.door_sweep=false --out "$out/val" > /dev/null
"$cdds" eval --suite "$repo/worlds/stress" --runs "$stress_runs" --seed "$seed" \
  --controllers "$controllers" "${args[@]}" --out "$out/stress" > /dev/null

# results.csv: controller, scenario, door_width, sweep, run, seed, outcome, success, collisions, ...
{
  echo "suite,actor,runs,successes,collisions"
  for suite in eval val stress; do
    awk -F, -v suite=$suite 'NR > 1 && !($1 in n) { order[++k] = $1 }
      NR > 1 { n[$1]++; s[$1] += $8; c[$1] += $9 }
      END { for (i = 1; i <= k; i++) { a = order[i]; print suite "," a "," n[a] "," s[a] "," c[a] } }' \
      "$out/$suite/results.csv"
  done
} > "$out/stress.csv"
awk -F, '{ printf "%-6s %-32s %6s %10s %10s\n", $1, $2, $3, $4, $5 }' "$out/stress.csv"
collisions=$(awk -F, 'NR > 1 { c += $5 } END { print c + 0 }' "$out/stress.csv")
echo "collisions: $collisions"
[ "$collisions" -eq 0 ] || exit 1
