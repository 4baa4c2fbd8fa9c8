# Shared by tools/sweep_eval.sh and tools/select_actor.sh (sourced, not run).
# shellcheck shell=bash

# eval_once OUT SETTINGS COMMAND...: runs COMMAND in a fresh directory OUT (its stdout and stderr
# to OUT/eval.log), unless OUT already holds a results.csv made with the same SETTINGS (a
# string); writes SETTINGS to OUT/settings when COMMAND succeeds. Exported, for GNU parallel.
eval_once() {
  local out=$1 settings=$2
  shift 2
  if [ -f "$out/results.csv" ] && [ "$(cat "$out/settings" 2> /dev/null)" = "$settings" ]; then
    return 0
  fi
  rm -rf "$out"
  mkdir -p "$out"
  "$@" > "$out/eval.log" 2>&1 && echo "$settings" > "$out/settings"
}
export -f eval_once
