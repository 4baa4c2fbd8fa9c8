# One results.csv of `cdds eval` (the cdds controller, each scenario at its nominal width:
# sweep == 0) summed into a leaderboard row. Prints "HEADER<TAB>ROW": HEADER is
# ",<s>_success,<s>_collisions,<s>_speed,<s>_jerk" per scenario s in name order; ROW is
# "successes,collisions,jerk" (totals over the scenarios; jerk the mean of the scenarios' mean
# jerkiness) followed by the per-scenario values: success and collision counts (runs), mean speed
# (m/s), mean jerkiness (rad/s^2). Used by tools/sweep_eval.sh and tools/select_actor.sh.
BEGIN { FS = "," }
NR == 1 { for (i = 1; i <= NF; i++) col[$i] = i; next }
$col["controller"] == "cdds" && $col["sweep"] == "0" {
  s = $col["scenario"]; seen[s] = 1; n[s]++
  succ[s] += $col["success"]; coll[s] += ($col["collisions"] > 0)
  speed[s] += $col["avg_speed"]; jerk[s] += $col["jerkiness_mean"]
}
END {
  k = 0; for (s in seen) names[++k] = s
  for (i = 1; i <= k; i++) for (j = i + 1; j <= k; j++)
    if (names[j] < names[i]) { t = names[i]; names[i] = names[j]; names[j] = t }
  head = ""; body = ""; ts = 0; tc = 0; tj = 0
  for (i = 1; i <= k; i++) {
    s = names[i]; ts += succ[s]; tc += coll[s]; tj += jerk[s] / n[s]
    head = head sprintf(",%s_success,%s_collisions,%s_speed,%s_jerk", s, s, s, s)
    body = body sprintf(",%d,%d,%.3f,%.2f", succ[s], coll[s], speed[s] / n[s], jerk[s] / n[s])
  }
  printf "%s\t%d,%d,%.3f%s\n", head, ts, tc, (k > 0 ? tj / k : 0), body
}
