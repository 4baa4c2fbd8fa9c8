#!/usr/bin/env bash
# The same sweep as tools/sweep.sh, as a Slurm job array: one array task per line of jobs.txt.
# Writes DIR/jobs.txt and DIR/slurm.sbatch, then submits it with sbatch when sbatch exists.
# See docs/sweeps.md.
#
# Usage: tools/sweep_slurm.sh --config C.yaml --space S.yaml --out DIR [--trials K]
#                             [--set key=value ...] [--cdds PATH] [--threads N]
#                             [--time HH:MM:SS] [--partition P] [--mem SIZE] [--max-parallel M]
#                             [--sbatch-option OPT ...] [--no-submit]
#                             [--sampler tpe|random [--workers W] [--storage URL]
#                              [--pruner median|none] [--enqueue "key=value ..."]]
#   --threads        CPUs per task, also the trial's --threads and OMP_NUM_THREADS (default 2)
#   --time           time limit per trial (default 04:00:00); at the limit Slurm sends SIGTERM
#                    and cdds checkpoints, so resubmitting continues the trial
#   --partition, --mem   passed to #SBATCH as given
#   --max-parallel   at most M trials at once (the array's %M)
#   --sbatch-option  one more "#SBATCH OPT" line, e.g. --sbatch-option=--account=abc (repeatable)
#   --no-submit      write the files only
#   --sampler        Optuna proposes the trials (as tools/sweep.sh --sampler): the array's W
#                    tasks are Optuna workers sharing one study (default storage
#                    sqlite:///DIR/optuna.db on the shared filesystem), each running trials
#                    one after another until the study has its trials; --time then limits a
#                    worker, and a trial it leaves at the limit is taken over, from its
#                    checkpoint, by a worker of the resubmitted array
#   --workers        with --sampler: array tasks (default 2); --pruner, --enqueue as sweep.sh
# The cluster needs a shared filesystem holding this checkout, the built cdds and DIR.
# Submitting the script again resumes the sweep: finished trials return at once, interrupted
# trials continue from their checkpoints.
set -euo pipefail
# shellcheck source=sweep/common.sh
source "$(dirname "$0")/sweep/common.sh"

config="" space="" out="" trials="" cdds="" threads=2 time_limit=04:00:00 partition="" mem=""
max_parallel="" submit=1 sampler="" workers=2 storage="" pruner=median
sets=()
extra=()
enqueue=()
while [ $# -gt 0 ]; do
  case $1 in
    --config) need_value "$1" $#; config=$2; shift 2 ;;
    --space) need_value "$1" $#; space=$2; shift 2 ;;
    --out) need_value "$1" $#; out=$2; shift 2 ;;
    --trials) need_value "$1" $#; trials=$2; shift 2 ;;
    --set) need_value "$1" $#; sets+=("$2"); shift 2 ;;
    --cdds) need_value "$1" $#; cdds=$2; shift 2 ;;
    --threads) need_value "$1" $#; threads=$2; shift 2 ;;
    --time) need_value "$1" $#; time_limit=$2; shift 2 ;;
    --partition) need_value "$1" $#; partition=$2; shift 2 ;;
    --mem) need_value "$1" $#; mem=$2; shift 2 ;;
    --max-parallel) need_value "$1" $#; max_parallel=$2; shift 2 ;;
    --sbatch-option) need_value "$1" $#; extra+=("$2"); shift 2 ;;
    --sbatch-option=*) extra+=("${1#--sbatch-option=}"); shift ;;
    --no-submit) submit=0; shift ;;
    --sampler) need_value "$1" $#; sampler=$2; shift 2 ;;
    --workers) need_value "$1" $#; workers=$2; shift 2 ;;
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
[ -f "$config" ] || die "--config $config: file not found"
[[ $threads =~ ^[1-9][0-9]*$ ]] || die "--threads '$threads': expected a positive integer"
[[ $time_limit =~ ^([0-9]+-)?[0-9]+(:[0-9]{2}){0,2}$ ]] ||
  die "--time '$time_limit': expected [D-]HH:MM:SS"
[ -z "$max_parallel" ] || [[ $max_parallel =~ ^[1-9][0-9]*$ ]] ||
  die "--max-parallel '$max_parallel': expected a positive integer"
for word in "$partition" "$mem" "${extra[@]+"${extra[@]}"}"; do
  case $word in *[[:space:]]*) die "sbatch option '$word' contains whitespace" ;; esac
done
if [ -n "$sampler" ]; then
  case $sampler in tpe | random) ;; *) die "--sampler '$sampler': expected tpe or random" ;; esac
  case $pruner in median | none) ;; *) die "--pruner '$pruner': expected median or none" ;; esac
  [[ $workers =~ ^[1-9][0-9]*$ ]] || die "--workers '$workers': expected a positive integer"
  /usr/bin/python3 -c 'import optuna' 2> /dev/null ||
    die "--sampler needs Optuna (Debian's python3-optuna; tools/install-deps.sh)"
else
  [ -z "$storage" ] && [ ${#enqueue[@]} -eq 0 ] || die "--storage and --enqueue need --sampler"
fi
check_sets "${sets[@]+"${sets[@]}"}"
config=$(abs_path "$config")
out=$(abs_path "$out")
[ -n "$cdds" ] || cdds=$sweep_default_cdds
cdds=$(abs_path "$cdds")
[ -x "$cdds" ] || echo "sweep_slurm: warning: $cdds is not an executable here" >&2

job_list=$(mktemp)
trap 'rm -f "$job_list"' EXIT
expand_space "$space" "$trials" > "$job_list"
count=$(wc -l < "$job_list")
base_sets="${sets[*]+"${sets[*]}"}"
if [ -n "$sampler" ]; then
  # The workers append each trial they ask the study for to jobs.txt.
  space=$(abs_path "$space")
  storage=${storage:-sqlite:///$out/optuna.db?timeout=60}
  worker=(/usr/bin/python3 "$sweep_tools_dir/optuna_worker.py" --tools "$sweep_tools_dir"
    --cdds "$cdds" --config "$config" --space "$space" --out "$out" --trials "$count"
    --sampler "$sampler" --storage "$storage" --pruner "$pruner" --jobs 1
    --base-sets "$base_sets" ${enqueue[@]+"${enqueue[@]}"})
  "${worker[@]}" --check || exit 2
  mkdir -p "$out/slurm"
  touch "$out/jobs.txt"
  cp "$space" "$out/space.yaml.tmp" && mv "$out/space.yaml.tmp" "$out/space.yaml"
  tasks=$workers
else
  write_job_list "$out" "$job_list"
  mkdir -p "$out/slurm"
  tasks=$count
fi

name=$(basename "$out")
array="1-$tasks${max_parallel:+%$max_parallel}"
script=$out/slurm.sbatch
{
  echo "#!/usr/bin/env bash"
  echo "# Written by tools/sweep_slurm.sh on $(date -u +%Y-%m-%dT%H:%M:%SZ): $count trials of"
  if [ -n "$sampler" ]; then
    echo "# $config from $space. Task N is Optuna worker N; resubmit to resume the sweep."
  else
    echo "# $config from $(abs_path "$space"). Task N runs line N of jobs.txt; resubmit to resume the sweep."
  fi
  echo "#SBATCH --job-name=cdds-sweep-$name"
  echo "#SBATCH --array=$array"
  echo "#SBATCH --cpus-per-task=$threads"
  echo "#SBATCH --ntasks=1"
  echo "#SBATCH --time=$time_limit"
  echo "#SBATCH --output=$out/slurm/%A_%a.out"
  [ -z "$partition" ] || echo "#SBATCH --partition=$partition"
  [ -z "$mem" ] || echo "#SBATCH --mem=$mem"
  for option in "${extra[@]+"${extra[@]}"}"; do echo "#SBATCH $option"; done
  echo "set -uo pipefail"
  echo 'task=${SLURM_ARRAY_TASK_ID:?run this script with sbatch (a job array)}'
  if [ -n "$sampler" ]; then  # task N is Optuna worker N
    printf 'exec'
    for word in "${worker[@]}"; do printf ' %s' "$(shell_quote "$word")"; done
    printf ' --threads "${SLURM_CPUS_PER_TASK:-%s}" --worker "$task"\n' "$threads"
  else  # task N runs line N of jobs.txt
    echo "jobs_file=$(shell_quote "$out/jobs.txt")"
    echo 'line=$(sed -n "${task}p" "$jobs_file")'
    echo 'if [ -z "$line" ]; then'
    echo '  echo "cdds sweep: no trial on line $task of $jobs_file" >&2'
    echo '  exit 2'
    echo 'fi'
    echo 'id=${line%%$'"'"'\t'"'"'*}'
    echo 'overrides=${line#*$'"'"'\t'"'"'}'
    printf 'exec %s %s %s %s 1 "${SLURM_CPUS_PER_TASK:-%s}" %s "$id" "$overrides"\n' \
      "$(shell_quote "$sweep_tools_dir/run_trial.sh")" "$(shell_quote "$cdds")" \
      "$(shell_quote "$config")" "$(shell_quote "$out")" "$threads" "$(shell_quote "$base_sets")"
  fi
} > "$script.tmp"
mv "$script.tmp" "$script"
chmod +x "$script"
bash -n "$script" || die "$script: generated script does not parse (a bug)"
if [ -n "$sampler" ]; then
  echo "sweep_slurm: $count trials from Optuna ($sampler, pruner $pruner), $tasks workers; wrote $script (array $array)"
else
  echo "sweep_slurm: $count trials; wrote $script (array $array)"
fi

if [ $submit -eq 0 ]; then
  exit 0
fi
if ! command -v sbatch > /dev/null; then
  echo "sweep_slurm: sbatch not found; submit on the cluster with: sbatch $script"
  exit 0
fi
sbatch "$script"
