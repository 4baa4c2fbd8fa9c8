#!/usr/bin/env bash
# tools/guard_stress.sh end to end on the shipped policy and the same actor without its guard:
# the variants' table, its figures against cdds eval's results, the exit code (1 as soon as a
# run collides), and the argument errors.
source "$(dirname "$0")/test_lib.sh"
use_real_cdds

shipped=$repo/policies/cdds_default.h5
expect_rc "unguarded copy" 0 "$cdds" export --actor "$shipped" --guard off --out bare.h5
expect_rc "stress, one actor unguarded" 1 "$repo/tools/guard_stress.sh" st "$shipped" bare.h5 \
  --runs 3 --val-runs 1 --stress-runs 2 --cdds "$cdds"
csv=st/stress.csv
expect_eq "header" "suite,actor,runs,successes,collisions" "$(head -n 1 $csv)"
expect_eq "rows: 3 suites x 2 actors x 4 variants" 24 "$(($(wc -l < $csv) - 1))"
expect_eq "variants" "cdds_default cdds_default_nofilter cdds_default_alone cdds_default_arb0 bare bare_nofilter bare_alone bare_arb0" \
  "$(awk -F, '$1 == "eval" { printf "%s%s", sep, $2; sep = " " }' $csv)"
expect_eq "eval runs: 6 scenarios x 3" 18 "$(csv_field $csv 1 runs)"
expect_eq "val runs: 5 scenarios x 1" 5 "$(csv_field $csv 9 runs)"
expect_eq "stress runs: 4 scenarios x 2" 8 "$(csv_field $csv 17 runs)"
expect_eq "suites" "eval val stress" \
  "$(awk -F, 'NR > 1 && !($1 in s) { s[$1]; printf "%s%s", sep, $1; sep = " " }' $csv)"
expect_eq "the guarded variants never collide" 0 \
  "$(awk -F, '$2 ~ /^cdds_default/ { c += $5 } END { print c + 0 }' $csv)"
bare=$(awk -F, '$2 ~ /^bare/ { c += $5 } END { print c + 0 }' $csv)
[ "$bare" -gt 0 ] || fail "the unguarded variants did not collide: $(cat $csv)"
expect_eq "successes are cdds eval's" \
  "$(awk -F, '$1 == "bare_arb0" { s += $8 } END { print s + 0 }' st/eval/results.csv)" \
  "$(awk -F, '$1 == "eval" && $2 == "bare_arb0" { print $4 }' $csv)"
expect_match "printed" "collisions: $bare" "$(cat out)"

expect_rc "stress, guarded only" 0 "$repo/tools/guard_stress.sh" ok "$shipped" \
  --runs 1 --val-runs 1 --stress-runs 1 --cdds "$cdds"
expect_match "printed" "collisions: 0" "$(cat out)"

expect_rc "no actor" 2 "$repo/tools/guard_stress.sh" x --cdds "$cdds"
expect_match "no actor message" "no actor given" "$(cat err)"
expect_rc "missing actor" 2 "$repo/tools/guard_stress.sh" x missing.h5 --cdds "$cdds"
expect_match "missing actor message" "missing.h5: no such file" "$(cat err)"
expect_rc "same name" 2 "$repo/tools/guard_stress.sh" x bare.h5 bare.h5 --cdds "$cdds"
expect_match "same name message" "two actors named 'bare'" "$(cat err)"
expect_rc "--runs" 2 "$repo/tools/guard_stress.sh" x bare.h5 --runs 0 --cdds "$cdds"
expect_match "--runs message" "expected a positive integer" "$(cat err)"
expect_rc "--stress-runs" 2 "$repo/tools/guard_stress.sh" x bare.h5 --stress-runs x --cdds "$cdds"
expect_match "--stress-runs message" "expected a non-negative integer, got 'x'" "$(cat err)"
echo "not an actor" > fake.h5
expect_rc "not an actor" 2 "$repo/tools/guard_stress.sh" y fake.h5 --runs 1 --cdds "$cdds"
expect_match "not an actor message" "cannot make its variants" "$(cat err)"
echo "guard_stress_test: ok"
