#!/usr/bin/env bash
# tools/select_actor.sh end to end: a configs/smoke.yaml run with snapshots, every actor of it
# evaluated on a two-scenario suite; checks the ranking, that the table's figures are the
# evaluation's, that the winner is copied and exported, that a re-run evaluates nothing again,
# and the argument errors.
source "$(dirname "$0")/test_lib.sh"
use_real_cdds

expect_rc "train" 0 "$cdds" train --config "$smoke" --out run --set checkpoint.snapshot_every=60
snapshots=$(find run/snapshots -name 'actor_*.h5' | wc -l)
[ "$snapshots" -ge 2 ] || fail "expected at least 2 snapshots, got $snapshots"
mkdir suite
cp "$repo/worlds/val/door_diagonal.yaml" "$repo/worlds/val/corridor_zigzag.yaml" suite/

expect_rc "select" 0 "$repo/tools/select_actor.sh" run --suite suite --runs 2 --cdds "$cdds"
board=run/select/selection.csv
[ -f $board ] || fail "no selection.csv"
expect_eq "header" "rank,actor,successes,collisions,jerk,corridor_zigzag_success,corridor_zigzag_collisions,corridor_zigzag_speed,corridor_zigzag_jerk,door_diagonal_success,door_diagonal_collisions,door_diagonal_speed,door_diagonal_jerk" "$(head -n 1 $board)"
expect_eq "rows: the snapshots, best_actor and actor" "$((snapshots + 2))" "$(($(wc -l < $board) - 1))"
tail -n +2 $board | awk -F, 'NR > 1 && ($3 > s || ($3 == s && ($4 < c || ($4 == c && $5 < j)))) { exit 1 }
  { s = $3; c = $4; j = $5 }' || fail "not ranked by successes, collisions, jerk: $(cat $board)"
for row in 1 2; do
  name=$(csv_field $board $row actor)
  results=run/select/$name/results.csv
  [ -f "$results" ] || fail "$name: no $results"
  expect_eq "$name successes" \
    "$(awk -F, '$1 == "cdds" && $4 == "0" { s += $8 } END { print s + 0 }' "$results")" \
    "$(csv_field $board $row successes)"
  expect_eq "$name runs (no door-width sweep)" 4 "$(($(wc -l < "$results") - 1))"
done
winner=$(csv_field $board 1 actor)
case $winner in actor | best_actor) src=run/$winner.h5 ;; *) src=run/snapshots/$winner.h5 ;; esac
cmp -s "$src" run/selected_actor.h5 || fail "selected_actor.h5 is not $src"
expect_match "printed" "selected: $winner" "$(cat out)"
expect_rc "export --which selected" 0 "$cdds" export --run run --which selected --out sel.h5
expect_rc "eval of the export" 0 "$cdds" eval --controllers cdds --policy sel.h5 \
  --world suite/door_diagonal.yaml --runs 2 --seed 7 --set eval.door_sweep=false --threads 1 --out ev
expect_eq "the export drives as the selected actor" \
  "$(awk -F, '$1 == "cdds" && $2 == "door_diagonal" { print $7, $8, $12 }' run/select/$winner/results.csv)" \
  "$(awk -F, '$1 == "cdds" { print $7, $8, $12 }' ev/results.csv)"

# A re-run with the same settings evaluates nothing again.
before=$(stat -c %Y "run/select/$winner/results.csv")
sleep 1
expect_rc "re-run" 0 "$repo/tools/select_actor.sh" run --suite suite --runs 2 --cdds "$cdds"
expect_eq "not evaluated again" "$before" "$(stat -c %Y "run/select/$winner/results.csv")"

expect_rc "--runs" 2 "$repo/tools/select_actor.sh" run --runs 0 --cdds "$cdds"
expect_match "--runs message" "expected a positive integer" "$(cat err)"
expect_rc "not a run" 2 "$repo/tools/select_actor.sh" suite --cdds "$cdds"
expect_match "not a run message" "not a run directory" "$(cat err)"
mkdir empty && cp run/config.yaml empty/
expect_rc "no actor" 2 "$repo/tools/select_actor.sh" empty --cdds "$cdds"
expect_match "no actor message" "no actor to choose from" "$(cat err)"
expect_rc "export without a selection" 2 "$cdds" export --run empty --which selected --out x.h5
expect_match "export message" "no selected_actor.h5" "$(cat err)"
echo "select_actor_test: ok"
