#!/usr/bin/env bash
# A hyper-parameter sweep: expands a space file into one `cdds train` per trial and runs them with
# GNU parallel, on this machine or on several over ssh. See docs/sweeps.md.
#
# Usage: tools/sweep.sh --config C.yaml --space S.yaml --out DIR [--jobs N] [--trials K]
#                       [--set key=value ...] [--threads N] [--cdds PATH]
#                       [--sshloginfile FILE [--ssh CMD] [--workdir DIR] [--return]
#                        [--retries N]] [--sampler tpe|random [--storage URL] [--pruner median|none]]
#                       [--dry-run]
#   --config        base config of every trial
#   --space         the space file (docs/sweeps.md, "Space files")
#   --out           the sweep directory: jobs.txt, joblog, trials/<id>/, leaderboard.csv
#   --jobs          trials at once per machine (default 1)
#   --trials        overrides the space's trials (random: draws; grid: a cap)
#   --set           an override applied to every trial before its own (repeatable)
#   --threads       threads per trial (default max(1, cores / jobs), computed where it runs)
#   --cdds          the cdds executable (default build/cdds of this checkout)
#   --sshloginfile  GNU parallel's login file: one "[N/]host" per line, ":" for this machine
#   --ssh           the ssh command for parallel (default ssh)
#   --workdir       remote working directory (default: this directory; a shared filesystem)
#   --return        no shared filesystem: remote hosts hold a checkout at --workdir, paths are
#                   relative to it, and each trial directory comes back with rsync
#   --retries       with --sshloginfile: a trial whose login broke (its machine went down) runs
#                   again on another, up to N times (default 2); finished trials never do
#   --retry-failed  run the failed trials again from scratch (their directories are kept as
#                   trials/<id>.failed-<time>)
#   --sampler       Optuna proposes each trial (ask and tell) instead of the space's own grid or
#                   random draws: tpe or random; --jobs workers here, or with --sshloginfile
#                   one worker per slot of every login (a shared filesystem, not --return),
#                   all sharing one study (docs/sweeps.md, "Optuna")
#   --storage       the study's storage (default sqlite:///OUT/optuna.db; any URL Optuna takes)
#   --enqueue       with --sampler: "key=value ..." settings Optuna tries first (repeatable)
#   --pruner        median (default: stop a trial whose evaluation falls below the median of the
#                   others' at the same evaluation) or none
#   --dry-run       print the job list and the parallel command, run nothing, write nothing
# Re-running the same command resumes the sweep: trials finished (ok or failed) are skipped,
# interrupted ones continue from their checkpoint. Exit code: 0 when every trial reached a final
# state (see the leaderboard for failures), 1 when some are unfinished, 2 on bad arguments.
set -euo pipefail
# shellcheck source=sweep/common.sh
source "$(dirname "$0")/sweep/common.sh"

config="" space="" out="" jobs=1 trials="" threads=auto cdds="" sshloginfile="" ssh=""
workdir="" return_mode=0 dry_run=0 retry_failed=0 retries=2 sampler="" storage="" pruner=median
sets=()
enqueue=()
while [ $# -gt 0 ]; do
  case $1 in
    --config) need_value "$1" $#; config=$2; shift 2 ;;
    --space) need_value "$1" $#; space=$2; shift 2 ;;
    --out) need_value "$1" $#; out=$2; shift 2 ;;
    --jobs) need_value "$1" $#; jobs=$2; shift 2 ;;
    --trials) need_value "$1" $#; trials=$2; shift 2 ;;
    --set) need_value "$1" $#; sets+=("$2"); shift 2 ;;
    --threads) need_value "$1" $#; threads=$2; shift 2 ;;
    --cdds) need_value "$1" $#; cdds=$2; shift 2 ;;
    --sshloginfile) need_value "$1" $#; sshloginfile=$2; shift 2 ;;
    --ssh) need_value "$1" $#; ssh=$2; shift 2 ;;
    --workdir) need_value "$1" $#; workdir=$2; shift 2 ;;
    --return) return_mode=1; shift ;;
    --retry-failed) retry_failed=1; shift ;;
    --retries) need_value "$1" $#; retries=$2; shift 2 ;;
    --dry-run) dry_run=1; shift ;;
    --sampler) need_value "$1" $#; sampler=$2; shift 2 ;;
    --storage) need_value "$1" $#; storage=$2; shift 2 ;;
    --pruner) need_value "$1" $#; pruner=$2; shift 2 ;;
    --enqueue) need_value "$1" $#; enqueue+=(--enqueue "$2"); shift 2 ;;
    -h | --help) sed -n '2,/^set -euo/p' "$0" | sed '$d;s/^# \{0,1\}//'; exit 0 ;;
    *) die "unknown option '$1' (see --help)" ;;
  esac
done
[ -n "$config" ] || die "--config is required"
[ -n "$space" ] || die "--space is required"
[ -n "$out" ] || die "--out is required"
[[ $jobs =~ ^[1-9][0-9]*$ ]] || die "--jobs '$jobs': expected a positive integer"
[[ $threads =~ ^(auto|[1-9][0-9]*)$ ]] || die "--threads '$threads': expected a positive integer"
check_sets "${sets[@]+"${sets[@]}"}"
if [ -n "$sshloginfile" ]; then
  [ -f "$sshloginfile" ] || die "--sshloginfile $sshloginfile: file not found"
else
  [ -z "$ssh$workdir" ] && [ $return_mode -eq 0 ] ||
    die "--ssh, --workdir and --return need --sshloginfile"
fi
[ -f "$config" ] || die "--config $config: file not found"
if [ -n "$sampler" ]; then
  case $sampler in tpe | random) ;; *) die "--sampler '$sampler': expected tpe or random" ;; esac
  case $pruner in median | none) ;; *) die "--pruner '$pruner': expected median or none" ;; esac
  [ $return_mode -eq 0 ] ||
    die "--sampler with --return: Optuna's workers share the study and the trial directories, so they need a shared filesystem"
  /usr/bin/python3 -c 'import optuna' 2> /dev/null ||
    die "--sampler needs Optuna (Debian's python3-optuna; tools/install-deps.sh)"
elif [ -n "$storage" ]; then
  die "--storage needs --sampler"
fi
command -v parallel > /dev/null || die "GNU parallel is not installed (tools/install-deps.sh)"

runner=$sweep_tools_dir/run_trial.sh
if [ $return_mode -eq 1 ]; then
  # Paths as the remote hosts see them: relative to the checkout at --workdir.
  [ -n "$workdir" ] || die "--return needs --workdir (the checkout's path on the remote hosts)"
  case $config$out in /*) die "--return needs --config and --out relative to --workdir" ;; esac
  runner=tools/sweep/run_trial.sh
  [ -n "$cdds" ] || cdds=build/cdds
else
  config=$(abs_path "$config")
  out=$(abs_path "$out")
  [ -n "$cdds" ] || cdds=$sweep_default_cdds
  cdds=$(abs_path "$cdds")
  [ -x "$cdds" ] || die "--cdds $cdds: not an executable (build it, or pass --cdds)"
  [ -n "$workdir" ] || workdir=$PWD
fi

# Tallies the trials' states from their directories (the job log cannot tell a failed trial,
# recorded and final, from a finished one), prints the leaderboard, exits.
tally_and_report() {
  local ok=0 failed=0 pruned=0 unfinished=0 id dir
  count=$(wc -l < "$out/jobs.txt")
  while IFS=$'\t' read -r id _; do
    dir=$out/trials/$id
    if grep -qs '"status"[[:space:]]*:[[:space:]]*"ok"' "$dir/summary.json"; then
      ok=$((ok + 1))
    elif grep -qs '^exit_code: [12]$' "$dir/failed"; then
      failed=$((failed + 1))
    elif [ -f "$dir/pruned" ]; then
      pruned=$((pruned + 1))
    else
      unfinished=$((unfinished + 1))
    fi
  done < "$out/jobs.txt"
  local pruned_text=""
  [ "$pruned" -eq 0 ] || pruned_text="$pruned pruned, "
  local runner_name=parallel
  [ -z "$sampler" ] || runner_name="Optuna workers'"
  echo "sweep: $count trials: $ok ok, $failed failed, $pruned_text$unfinished unfinished" \
    "($runner_name exit $par_rc)"
  if command -v jq > /dev/null && [ $((ok + failed + pruned)) -gt 0 ]; then
    "$sweep_repo_dir/tools/sweep_report.sh" "$out" || true
  fi
  [ "$unfinished" -eq 0 ] || exit 1
  exit 0
}

job_list=$(mktemp)
trap 'rm -f "$job_list"' EXIT
expand_space "$space" "$trials" > "$job_list"
count=$(wc -l < "$job_list")

if [ -n "$sampler" ]; then
  # Optuna: the workers ask the study for trials and append them to jobs.txt themselves.
  [ $dry_run -eq 0 ] || { echo "# $count trials proposed by Optuna's $sampler sampler"; exit 0; }
  mkdir -p "$out"
  printf '%s' "$(date -u +%Y-%m-%dT%H:%M:%SZ)" >> "$out/sweep.log"
  printf ' %q' "$0" "$@" >> "$out/sweep.log"
  echo >> "$out/sweep.log"
  cp "$space" "$out/space.yaml.tmp" && mv "$out/space.yaml.tmp" "$out/space.yaml"
  touch "$out/jobs.txt"
  storage=${storage:-sqlite:///$out/optuna.db?timeout=60}  # writers wait for each other
  echo "sweep: $count trials from Optuna ($sampler, pruner $pruner), $jobs workers; $out"
  space=$(abs_path "$space")
  worker=(/usr/bin/python3 "$sweep_tools_dir/optuna_worker.py" --tools "$sweep_tools_dir"
    --cdds "$cdds" --config "$config" --space "$space" --out "$out" --trials "$count"
    --sampler "$sampler" --storage "$storage" --pruner "$pruner" --jobs "$jobs"
    --threads "$threads" --base-sets "${sets[*]+"${sets[*]}"}" ${enqueue[@]+"${enqueue[@]}"})
  par_rc=0
  if [ -z "$sshloginfile" ]; then
    pids=()
    for w in $(seq 0 $((jobs - 1))); do
      "${worker[@]}" --worker "$w" &
      pids+=($!)
      sleep 0.5  # the first worker creates the study
    done
    for p in "${pids[@]}"; do wait "$p" || par_rc=$?; done
  else
    # One worker per slot of every login ("N/host" has N, a bare host --jobs), started by GNU
    # parallel over ssh; a worker whose login breaks runs again on another (--retries), and
    # takes over the trial it left (RUNNING in the study, its lock free) from its checkpoint.
    [[ $retries =~ ^[0-9]+$ ]] || die "--retries '$retries': expected a non-negative integer"
    slots=$(awk -v jobs="$jobs" '
      { sub(/#.*/, ""); gsub(/[ \t]/, "") } $0 == "" { next }
      match($0, /^[0-9]+\//) { n += substr($0, 1, RLENGTH - 1); next } { n += jobs }
      END { print n + 0 }' "$sshloginfile")
    [ "$slots" -gt 0 ] || die "--sshloginfile $sshloginfile: no login"
    "${worker[@]}" --check || exit 2  # a bad space or --enqueue, said here, not once per login
    echo "sweep: $slots Optuna workers over $sshloginfile"
    worker_cmd=""
    for word in "${worker[@]}"; do worker_cmd="$worker_cmd$(shell_quote "$word") "; done
    par=(parallel --will-cite --jobs "$jobs" --joblog "$out/workers.joblog" --line-buffer
      --termseq TERM,120000,KILL,25 --sshloginfile "$sshloginfile" --workdir "$workdir"
      --delay 0.5)
    [ "$retries" -eq 0 ] || par+=(--retries "$((retries + 1))")
    [ -z "$ssh" ] || par+=(--ssh "$ssh")
    set +e
    "${par[@]}" "$worker_cmd--worker {1}" ::: $(seq 0 $((slots - 1)))
    par_rc=$?  # parallel's: how many workers failed
    set -e
  fi
  [ -n "$sshloginfile" ] || [ "$par_rc" -ne 2 ] || exit 2  # a bad storage: the worker said why
  tally_and_report
fi

par=(parallel --will-cite --colsep '\t' --jobs "$jobs" --joblog "$out/joblog" --resume-failed
  --termseq TERM,120000,KILL,25 --line-buffer)
if [ -n "$sshloginfile" ]; then
  [[ $retries =~ ^[0-9]+$ ]] || die "--retries '$retries': expected a non-negative integer"
  par+=(--sshloginfile "$sshloginfile" --workdir "$workdir")
  [ "$retries" -eq 0 ] || par+=(--retries "$((retries + 1))")
  [ -z "$ssh" ] || par+=(--ssh "$ssh")
  [ $return_mode -eq 0 ] || par+=(--return "$out/trials/{1}")
fi
# parallel joins the command's words into one shell command line: quote the fixed ones.
base_sets="${sets[*]+"${sets[*]}"}"
trial_cmd=""
for word in "$runner" "$cdds" "$config" "$out" "$jobs" "$threads" "$base_sets"; do
  trial_cmd="$trial_cmd$(shell_quote "$word") "
done
par+=("$trial_cmd{1} {2}")

if [ $dry_run -eq 1 ]; then
  echo "# $count trials of $config from $space"
  cat "$job_list"
  printf '# run with:'
  printf ' %q' "${par[@]}"
  printf ' :::: %q\n' "$out/jobs.txt"
  exit 0
fi

write_job_list "$out" "$job_list"
cp "$space" "$out/space.yaml.tmp" && mv "$out/space.yaml.tmp" "$out/space.yaml"
printf '%s' "$(date -u +%Y-%m-%dT%H:%M:%SZ)" >> "$out/sweep.log"
printf ' %q' "$0" "$@" >> "$out/sweep.log"
echo >> "$out/sweep.log"

if [ $retry_failed -eq 1 ] && [ -f "$out/joblog" ]; then
  # Forget the failed trials: move their directories aside, drop their job log lines (the job
  # log's Seq is the trial's line in jobs.txt, which is its id).
  stamp=$(date -u +%Y%m%dT%H%M%SZ)
  retry_seqs=""
  while IFS=$'\t' read -r id _; do
    if grep -qs '^exit_code: [12]$' "$out/trials/$id/failed"; then
      mv "$out/trials/$id" "$out/trials/$id.failed-$stamp"
      retry_seqs="$retry_seqs $((10#$id))"
    fi
  done < "$out/jobs.txt"
  awk -F'\t' -v seqs="$retry_seqs" '
    BEGIN { n = split(seqs, s, " "); for (i = 1; i <= n; i++) drop[s[i]] = 1 }
    NR == 1 || !($1 in drop)' "$out/joblog" > "$out/joblog.tmp"
  mv "$out/joblog.tmp" "$out/joblog"
  echo "sweep: retrying $(echo $retry_seqs | wc -w) failed trials"
fi

echo "sweep: $count trials, $jobs at a time${sshloginfile:+ per host of $sshloginfile}; $out"
set +e
"${par[@]}" :::: "$out/jobs.txt"
par_rc=$?
set -e

tally_and_report
