# Shared by tools/sweep.sh and tools/sweep_slurm.sh (sourced, not run).
# shellcheck shell=bash

sweep_tools_dir=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
sweep_repo_dir=$(dirname "$(dirname "$sweep_tools_dir")")
# The cdds of this checkout, or PREFIX/bin/cdds when installed in PREFIX/share/cdds/tools/.
sweep_default_cdds=$sweep_repo_dir/build/cdds
[ -f "$sweep_repo_dir/CMakeLists.txt" ] ||
  sweep_default_cdds=$(cd "$sweep_repo_dir/../.." && pwd)/bin/cdds

die() {
  echo "sweep: error: $*" >&2
  exit 2
}

# abs_path PATH: PATH made absolute (the file need not exist).
abs_path() {
  case $1 in
    /*) printf '%s\n' "$1" ;;
    *) printf '%s/%s\n' "$PWD" "${1#./}" ;;
  esac
}

# shell_quote WORD: WORD in single quotes, for a POSIX shell command line.
shell_quote() {
  printf "'%s'" "${1//\'/\'\\\'\'}"
}

# need_value OPTION ARGC: fails unless OPTION has a value after it.
need_value() {
  [ "$2" -ge 2 ] || die "$1 needs a value"
}

# expand_space SPACE TRIALS: prints the job list of SPACE ("ID<TAB>key=v key=v ..." lines);
# TRIALS (may be empty) overrides the space's trials. Exits 2 on a bad space file.
expand_space() {
  [ -f "$1" ] || die "$1: space file not found"
  awk -v trials_override="$2" -f "$sweep_tools_dir/expand_space.awk" "$1" || exit 2
}

# write_job_list SWEEP_DIR JOBS_FILE: installs JOBS_FILE as SWEEP_DIR/jobs.txt. An existing job
# list must be the same or a prefix of the new one (a sweep grown with more --trials); anything
# else would pair the job log's entries with other trials.
write_job_list() {
  local dir=$1 new=$2 old=$1/jobs.txt n
  if [ -f "$old" ]; then
    n=$(wc -l < "$old")
    if ! head -n "$n" "$new" | cmp -s - "$old"; then
      die "$old: the sweep's job list differs from this space's expansion" \
        "(a changed space or seed); use a new --out"
    fi
  fi
  mkdir -p "$dir/trials" || die "$dir: cannot create"
  cp "$new" "$old.tmp" && mv "$old.tmp" "$old"
}

# check_sets KEY=VALUE...: each --set given to the sweep is key=value.
check_sets() {
  local kv
  for kv in "$@"; do
    case $kv in
      *[[:space:]]*) die "--set '$kv': values cannot contain whitespace" ;;
      [A-Za-z_]*=*) ;;
      *) die "--set '$kv': expected key.path=value" ;;
    esac
  done
}
