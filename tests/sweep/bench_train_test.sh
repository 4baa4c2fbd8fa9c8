#!/usr/bin/env bash
# tools/bench_train.sh end to end on configs/smoke.yaml: the per-run lines, that each run's rate
# is the one its metrics.csv gives, that the projection follows from the median rate and wall
# time, --keep, and the argument errors.
source "$(dirname "$0")/test_lib.sh"
use_real_cdds
cfg=$work/steps.yaml
# The smoke config bounded by steps rather than episodes: 400 of a "full" 4000 steps.
sed -e 's/^  total_episodes: 8/  total_episodes: 0/' -e 's/^  total_steps: 0/  total_steps: 4000/' \
  "$smoke" > "$cfg"
sed -i "s#\.\./worlds/#$repo/worlds/#" "$cfg"

expect_rc "bench" 0 "$repo/tools/bench_train.sh" --config "$cfg" --steps 400 --runs 3 --threads 1 \
  --cdds "$cdds" --keep runs
out=$(cat "$work/out")
expect_eq "run lines" 3 "$(grep -c '^run [123]: ' <<< "$out")"
for r in 1 2 3; do
  [ -f runs/run$r/metrics.csv ] || fail "run $r: no metrics.csv kept"
  n=$(jq -r .env_steps runs/run$r/summary.json)
  # A run ends with the episode that reaches its steps.
  [ "$n" -ge 400 ] && [ "$n" -lt 440 ] || fail "run $r: $n env steps, expected 400 to 439"
  # The rate from the first episode ending at or past step 200 to the last one.
  want=$(awk -F, 'NR > 1 && $2 >= 200 && n0 == "" { n0 = $2; t0 = $13 } NR > 1 { n1 = $2; t1 = $13 }
    END { printf "%.1f", (n1 - n0) / (t1 - t0) }' runs/run$r/metrics.csv)
  expect_match "run $r rate" "^run $r: $n env steps in [0-9.]+ s; second half $want env steps/s$" \
    "$(grep "^run $r: " <<< "$out")"
done
rates=$(grep -oE 'second half [0-9.]+' <<< "$out" | awk '{ print $3 }' | sort -g)
median=$(sed -n 2p <<< "$rates")
wall=$(for r in 1 2 3; do jq -r .wall_time_s runs/run$r/summary.json; done | sort -g | sed -n 2p)
n=$(for r in 1 2 3; do jq -r .env_steps runs/run$r/summary.json; done | sort -g | sed -n 2p)
want=$(awk -v w="$wall" -v n="$n" -v r="$median" 'BEGIN { printf "%.0f", w + (4000 - n) / r }')
expect_match "summary" "^median: $median env steps/s; projected $want s \([0-9.]+ min\) for 4000 steps$" \
  "$(tail -n 1 <<< "$out")"

# --total and a --set train.total_steps name the projected length.
expect_rc "--total" 0 "$repo/tools/bench_train.sh" --config "$cfg" --steps 400 --runs 1 --threads 1 \
  --cdds "$cdds" --total 8000
expect_match "--total" "for 8000 steps$" "$(tail -n 1 "$work/out")"
expect_rc "--set" 0 "$repo/tools/bench_train.sh" --config "$cfg" --steps 400 --runs 1 --threads 1 \
  --cdds "$cdds" --set train.total_steps=6000
expect_match "--set train.total_steps" "for 6000 steps$" "$(tail -n 1 "$work/out")"

# Errors: exit 2 with a message naming the argument; a failing training exits 1.
expect_rc "--steps 0" 2 "$repo/tools/bench_train.sh" --config "$cfg" --steps 0 --cdds "$cdds"
expect_match "--steps message" "--steps '0': expected a positive integer" "$(cat err)"
expect_rc "no config" 2 "$repo/tools/bench_train.sh" --config nope.yaml --cdds "$cdds"
expect_match "no config message" "--config nope.yaml: no such file" "$(cat err)"
expect_rc "episodes-bounded config" 2 "$repo/tools/bench_train.sh" --config "$smoke" --cdds "$cdds"
expect_match "episodes message" "total_steps is 0 .*give --total N" "$(cat err)"
expect_rc "steps beyond total" 2 "$repo/tools/bench_train.sh" --config "$cfg" --steps 5000 --cdds "$cdds"
expect_match "beyond message" "--steps 5000 is more than the full run's 4000 steps" "$(cat err)"
expect_rc "unknown" 2 "$repo/tools/bench_train.sh" --frobnicate --cdds "$cdds"
expect_match "unknown message" "unknown argument '--frobnicate'" "$(cat err)"
expect_rc "bad --set" 1 "$repo/tools/bench_train.sh" --config "$cfg" --steps 400 --runs 1 \
  --cdds "$cdds" --set td3.batch_size=-3
expect_match "bad --set message" "run 1 failed" "$(cat err)"
expect_match "bad --set names the key" "batch_size" "$(cat err)"
echo "bench_train_test: ok"
