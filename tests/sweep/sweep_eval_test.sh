#!/usr/bin/env bash
# tools/sweep_eval.sh end to end: a tiny sweep of configs/smoke.yaml (2 ok trials, 1 failed),
# each ok trial exported and evaluated on a two-scenario suite; checks the ranking, that the
# leaderboard's figures are the evaluation's, that a re-run evaluates nothing again, and the
# argument errors.
source "$(dirname "$0")/test_lib.sh"
use_real_cdds

cat > tiny.yaml << 'YAML'
mode: grid
params:
  - {key: td3.tau, values: [0.005, 0.02, fast]}
YAML
expect_rc "sweep" 0 "$repo/tools/sweep.sh" --config "$smoke" --space tiny.yaml --out sw --cdds "$cdds" --jobs 2
mkdir suite
cp "$repo/worlds/eval/wall_follow.yaml" "$repo/worlds/eval/door_open.yaml" suite/

expect_rc "sweep_eval" 0 "$repo/tools/sweep_eval.sh" sw --runs 1 --jobs 2 --suite suite --cdds "$cdds"
lb=sw/eval_leaderboard.csv
[ -f $lb ] || fail "no eval_leaderboard.csv"
expect_eq "header" "rank,trial,successes,collisions,jerk,door_open_success,door_open_collisions,door_open_speed,door_open_jerk,wall_follow_success,wall_follow_collisions,wall_follow_speed,wall_follow_jerk,td3.tau" "$(head -n 1 $lb)"
expect_eq "the ok trials only" "2" "$(($(wc -l < $lb) - 1))"
expect_eq "trials" "0001 0002" "$(tail -n +2 $lb | cut -d, -f2 | sort | paste -sd' ' -)"
tail -n +2 $lb | awk -F, 'NR > 1 && ($3 > s || ($3 == s && $4 < c)) { exit 1 } { s = $3; c = $4 }' ||
  fail "not ranked by successes, then collisions: $(cat $lb)"
for row in 1 2; do
  id=$(csv_field $lb $row trial)
  results=sw/trials/$id/eval_latest/results.csv
  [ -f "$results" ] || fail "trial $id: no $results"
  [ -f sw/trials/$id/eval_latest/actor.h5 ] || fail "trial $id: no exported actor"
  expect_eq "trial $id wall_follow success" \
    "$(awk -F, '$1 == "cdds" && $2 == "wall_follow" && $4 == "0" { s += $8 } END { print s + 0 }' "$results")" \
    "$(csv_field $lb $row wall_follow_success)"
  expect_eq "trial $id runs" 2 "$(awk -F, '$4 == "0"' "$results" | wc -l)"
  expect_eq "trial $id override" "$(sed -n "$((10#$id))p" sw/jobs.txt | sed 's/.*=//')" \
    "$(csv_field $lb $row td3.tau)"
done
expect_match "printed" "2 trials evaluated" "$(cat out)"

# A re-run with the same settings evaluates nothing again.
before=$(stat -c %Y sw/trials/0001/eval_latest/results.csv)
sleep 1
expect_rc "re-run" 0 "$repo/tools/sweep_eval.sh" sw --runs 1 --suite suite --cdds "$cdds"
expect_eq "not evaluated again" "$before" "$(stat -c %Y sw/trials/0001/eval_latest/results.csv)"

# --which best ranks in its own file and leaves the latest actors' leaderboard as it was.
latest_board=$(cat $lb)
expect_rc "--which best" 0 "$repo/tools/sweep_eval.sh" sw --which best --runs 1 --suite suite --cdds "$cdds"
[ -f sw/eval_leaderboard_best.csv ] || fail "no eval_leaderboard_best.csv"
[ -f sw/trials/0001/eval_best/results.csv ] || fail "no eval_best results"
expect_eq "latest leaderboard kept" "$latest_board" "$(cat $lb)"
expect_eq "best leaderboard rows" "2" "$(($(wc -l < sw/eval_leaderboard_best.csv) - 1))"

expect_rc "--which" 2 "$repo/tools/sweep_eval.sh" sw --which first --cdds "$cdds"
expect_match "--which message" "expected latest or best" "$(cat err)"
expect_rc "--runs" 2 "$repo/tools/sweep_eval.sh" sw --runs 0 --cdds "$cdds"
expect_rc "not a sweep" 2 "$repo/tools/sweep_eval.sh" suite --cdds "$cdds"
expect_match "not a sweep message" "not a sweep directory" "$(cat err)"
echo "sweep_eval_test: ok"
