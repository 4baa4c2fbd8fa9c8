#!/usr/bin/env bash
# The evaluation under sensor and user faults (issue 23; docs/evaluation.md, "Faults"): an
# exported actor as given (cdds), without its footprint guard (unguarded: `cdds export --guard
# off`), the guard alone on the user's command (guard_only: `--arbitration 0:0.01
# --output-filter 0`, so the actor's share is 0 at every range), VFH+ and brs, on worlds/eval
# (doors at their 0.81 m) and worlds/stress (boxes drawn anew in every run), once per fault
# level. Every level is a set of `cdds eval --set faults.KEY=VALUE` (docs/formats.md, "Fault
# file"); the levels are listed below.
#
# Usage: tools/fault_suite.sh OUT [--policy ACTOR.h5] [--levels all|targets|NAME,NAME...]
#                             [--runs N] [--stress-runs N] [--seed S] [--controllers LIST]
#                             [--threads N] [--cdds PATH]
#   --policy       the actor (default policies/cdds_default.h5)
#   --levels       all (default), targets (the issue's targets: none and one level per fault),
#                  or a comma-separated list of level names
#   --runs         runs per scenario of worlds/eval (default 50)
#   --stress-runs  runs per scenario of worlds/stress (default 50)
#   --seed         the stress runs' base seed (default 11; worlds/eval uses cdds eval's 1)
#   --controllers  of cdds, unguarded, guard_only, vfh, brs (default all five)
#   --threads      cdds eval's --threads (default 1)
#
# Outputs in OUT/: actors/, <level>/eval and <level>/stress (cdds eval's outputs), faults.csv
# (every level's faults.csv rows, with the suite) and table.md: per level and controller,
# runs, successes, collisions, mean speed (m/s, mean over runs), the share of control periods
# whose command the guard changed, and door success (worlds/eval's door worlds and
# worlds/stress's door_boxes and hallway_door_boxes, all at 0.81 m). Exit code 0 when the cdds
# controller never collided, 1 when it did, 2 on bad arguments.
set -euo pipefail

die() {
  echo "fault_suite: error: $*" >&2
  exit 2
}

# name|--set arguments (space-separated faults.KEY=VALUE; "-" for none)
all_levels=(
  "none|-"
  "dropout10|faults.lidar.dropout=0.1"
  "dropout30|faults.lidar.dropout=0.3"
  "dropout50|faults.lidar.dropout=0.5"
  "burst5|faults.lidar.burst_share=0.05"
  "burst10|faults.lidar.burst_share=0.1"
  "burst20|faults.lidar.burst_share=0.2"
  "incidence80|faults.lidar.incidence_max=1.3963"
  "incidence70|faults.lidar.incidence_max=1.2217"
  "incidence60|faults.lidar.incidence_max=1.0472"
  "glass25|faults.lidar.glass_boxes=0.25"
  "glass50|faults.lidar.glass_boxes=0.5"
  "glass100|faults.lidar.glass_boxes=1"
  "glass100normal10|faults.lidar.glass_boxes=1 faults.lidar.glass_return=0.1745"
  "glass100normal20|faults.lidar.glass_boxes=1 faults.lidar.glass_return=0.3491"
  "dust0.1|faults.lidar.spurious=0.001"
  "dust1|faults.lidar.spurious=0.01"
  "dust5|faults.lidar.spurious=0.05"
  "latency1|faults.lidar.latency=1"
  "latency2|faults.lidar.latency=2"
  "latency3|faults.lidar.latency=3"
  "latency1arrival|faults.lidar.latency=1 faults.lidar.stamp=arrival"
  "scandrop10|faults.lidar.scan_drop=0.1"
  "scandrop30|faults.lidar.scan_drop=0.3"
  "scandrop50|faults.lidar.scan_drop=0.5"
  "odom-5|faults.odometry.scale_v=-0.05 faults.odometry.scale_omega=-0.05"
  "odom+5|faults.odometry.scale_v=0.05 faults.odometry.scale_omega=0.05"
  "odom-10|faults.odometry.scale_v=-0.1 faults.odometry.scale_omega=-0.1"
  "bias|faults.odometry.bias_v=0.02 faults.odometry.bias_omega=0.02"
  "slip5|faults.odometry.slip=0.05"
  "slip20|faults.odometry.slip=0.2"
  "tremor1|faults.user.tremor_hz=4 faults.user.tremor_amplitude_v=0.05 faults.user.tremor_amplitude_omega=0.2"
  "tremor2|faults.user.tremor_hz=4 faults.user.tremor_amplitude_v=0.1 faults.user.tremor_amplitude_omega=0.4"
  "tremor3|faults.user.tremor_hz=4 faults.user.tremor_amplitude_v=0.2 faults.user.tremor_amplitude_omega=0.8"
  "letgo5|faults.user.let_go_rate=0.05"
  "letgo20|faults.user.let_go_rate=0.2"
  "letgo50|faults.user.let_go_rate=0.5"
  "mix|faults.lidar.dropout=0.1 faults.lidar.burst_share=0.05 faults.lidar.incidence_max=1.2217 faults.lidar.spurious=0.001 faults.lidar.latency=1 faults.lidar.scan_drop=0.1 faults.odometry.scale_v=-0.03 faults.odometry.scale_omega=-0.03 faults.odometry.slip=0.02 faults.user.tremor_hz=4 faults.user.tremor_amplitude_v=0.05 faults.user.tremor_amplitude_omega=0.2 faults.user.let_go_rate=0.05"
)
target_names="none,dropout30,burst10,incidence70,glass100,latency1,latency1arrival,odom-5,odom+5,tremor2,mix"

repo=$(cd "$(dirname "$0")/.." && pwd)
out="" policy=$repo/policies/cdds_default.h5 levels=all runs=50 stress_runs=50 seed=11
controllers="cdds,unguarded,guard_only,vfh,brs" threads=1 cdds=$repo/build/cdds
[ -f "$repo/CMakeLists.txt" ] || cdds=$(cd "$repo/../.." && pwd)/bin/cdds  # installed: PREFIX/share/cdds/tools/
while [ $# -gt 0 ]; do
  case $1 in
    --policy | --levels | --runs | --stress-runs | --seed | --controllers | --threads | --cdds)
      [ $# -ge 2 ] || die "$1 needs a value"
      case $1 in
        --policy) policy=$2 ;; --levels) levels=$2 ;; --runs) runs=$2 ;;
        --stress-runs) stress_runs=$2 ;; --seed) seed=$2 ;; --controllers) controllers=$2 ;;
        --threads) threads=$2 ;; --cdds) cdds=$2 ;;
      esac
      shift 2 ;;
    -h | --help) sed -n '2,/^set -euo/p' "$0" | sed '$d;s/^# \{0,1\}//'; exit 0 ;;
    -*) die "unknown option '$1'" ;;
    *) [ -z "$out" ] || die "unexpected argument '$1'"; out=$1; shift ;;
  esac
done
[ -n "$out" ] || die "no output directory (usage: tools/fault_suite.sh OUT [options])"
for n in "$runs" "$stress_runs" "$seed" "$threads"; do
  [[ $n =~ ^[0-9]+$ ]] || die "--runs, --stress-runs, --seed, --threads: expected a non-negative integer, got '$n'"
done
[ "$runs" -gt 0 ] && [ "$stress_runs" -gt 0 ] || die "--runs, --stress-runs: expected a positive integer"
[ -x "$cdds" ] || die "--cdds: $cdds is not an executable (build first: tools/build.sh)"
[ -f "$policy" ] || die "--policy: $policy: no such file"
case $levels in all) wanted="" ;; targets) wanted=$target_names ;; *) wanted=$levels ;; esac
chosen=()
if [ -z "$wanted" ]; then
  chosen=("${all_levels[@]}")
else
  IFS=, read -r -a names <<< "$wanted"
  for name in "${names[@]}"; do
    found=""
    for l in "${all_levels[@]}"; do [ "${l%%|*}" = "$name" ] && found=$l; done
    [ -n "$found" ] || die "--levels: unknown level '$name'"
    chosen+=("$found")
  done
fi
IFS=, read -r -a wanted_controllers <<< "$controllers"
args=() names=()
mkdir -p "$out/actors"
for c in "${wanted_controllers[@]}"; do
  case $c in
    cdds) cp "$policy" "$out/actors/cdds.h5" ;;
    unguarded) "$cdds" export --actor "$policy" --guard off --out "$out/actors/unguarded.h5" > /dev/null ;;
    guard_only) "$cdds" export --actor "$policy" --arbitration 0:0.01 --output-filter 0 \
                  --out "$out/actors/guard_only.h5" > /dev/null ;;
    vfh | brs) ;;
    *) die "--controllers: unknown controller '$c' (cdds, unguarded, guard_only, vfh, brs)" ;;
  esac
  case $c in vfh | brs) ;; *) args+=(--policy "$c=$out/actors/$c.h5") ;; esac
done

echo "suite,faults,controller,scenario,door_width,runs,successes,collisions,avg_speed,steps,guarded_steps" > "$out/faults.csv"
for l in "${chosen[@]}"; do
  name=${l%%|*} sets=${l#*|}
  set_args=()
  if [ "$sets" != "-" ]; then for s in $sets; do set_args+=(--set "$s"); done; fi
  "$cdds" eval --suite "$repo/worlds/eval" --runs "$runs" --controllers "$controllers" "${args[@]}" \
    --set eval.door_sweep=false "${set_args[@]}" --threads "$threads" --out "$out/$name/eval" > /dev/null
  "$cdds" eval --suite "$repo/worlds/stress" --runs "$stress_runs" --seed "$seed" \
    --controllers "$controllers" "${args[@]}" "${set_args[@]}" --threads "$threads" \
    --out "$out/$name/stress" > /dev/null
  for suite in eval stress; do
    tail -n +2 "$out/$name/$suite/faults.csv" | sed "s/^/$suite,/;s/^\([a-z]*\),[^,]*,/\1,$name,/" >> "$out/faults.csv"
  done
  echo "fault_suite: $name done" >&2
done

# The table: per level and controller, both suites summed.
awk -F, -v order="$controllers" '
  NR == 1 { next }
  { key = $2 SUBSEP $3
    if (!(key in runs)) { levels[++nl] = $2; seen[$2]++ }
    runs[key] += $6; succ[key] += $7; coll[key] += $8; speed[key] += $9 * $6
    steps[key] += $10; guarded[key] += $11
    if ($5 != "") { druns[key] += $6; dsucc[key] += $7 }
    if ($1 == "stress") { scoll[key] += $8 } }
  END {
    n = split(order, cs, ",")
    print "| faults | controller | runs | success % | collisions (eval + stress) | speed m/s | guard changed % | door success at 0.81 m % |"
    print "|---|---|---|---|---|---|---|---|"
    for (i = 1; i <= nl; i++) {
      if (done[levels[i]]++) continue
      for (j = 1; j <= n; j++) {
        key = levels[i] SUBSEP cs[j]
        if (!(key in runs)) continue
        g = (cs[j] == "vfh" || cs[j] == "brs") ? "-" : sprintf("%.1f", 100 * guarded[key] / steps[key])
        printf "| %s | %s | %d | %.0f | %d (%d + %d) | %.2f | %s | %.0f |\n", levels[i], cs[j], runs[key],
          100 * succ[key] / runs[key], coll[key], coll[key] - scoll[key], scoll[key],
          speed[key] / runs[key], g, druns[key] ? 100 * dsucc[key] / druns[key] : 0
      }
    }
  }' "$out/faults.csv" > "$out/table.md"
cat "$out/table.md"
if awk -F, 'NR > 1 && $3 == "cdds" && $8 > 0 { bad = 1 } END { exit bad ? 0 : 1 }' "$out/faults.csv"; then
  exit 1
fi
exit 0
