# Helpers for the install tests (sourced). Each test script runs in a fresh temporary directory,
# removed at its end (with anything it started), and fails on the first broken expectation with
# a message naming it. ctest passes CDDS_BUILD_DIR (the build to install), CDDS_VERSION
# (project(VERSION)), CDDS_INSTALL_LIBDIR (GNUInstallDirs' libdir) and CDDS_WITH_ROS.
# shellcheck shell=bash
set -euo pipefail

repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
build=${CDDS_BUILD_DIR:?CDDS_BUILD_DIR: the build directory to install}
version=${CDDS_VERSION:?CDDS_VERSION: the project version}
libdir=${CDDS_INSTALL_LIBDIR:-lib}
work=$(mktemp -d "${TMPDIR:-/tmp}/cdds_install_test.XXXXXX")
started=()
cleanup() {
  local pid
  for pid in "${started[@]+"${started[@]}"}"; do kill "$pid" 2> /dev/null || true; done
  for pid in "${started[@]+"${started[@]}"}"; do wait "$pid" 2> /dev/null || true; done
  rm -rf "$work"
}
trap cleanup EXIT
cd "$work"

fail() {
  echo "FAIL: $*" >&2
  exit 1
}

# expect_eq WHAT EXPECTED ACTUAL
expect_eq() {
  [ "$2" = "$3" ] || fail "$1: expected '$2', got '$3'"
}

# expect_match WHAT REGEX TEXT
expect_match() {
  printf '%s\n' "$3" | grep -Eq -- "$2" || fail "$1: '$3' does not match /$2/"
}

# expect_rc WHAT CODE COMMAND...: runs COMMAND, checks its exit code; its output is in
# $work/out and $work/err.
expect_rc() {
  local what=$1 code=$2 rc=0
  shift 2
  "$@" > "$work/out" 2> "$work/err" || rc=$?
  [ "$rc" -eq "$code" ] ||
    fail "$what: exit code $rc, expected $code; stdout: $(tail -n 20 "$work/out"); stderr: $(tail -n 20 "$work/err")"
}

# expect_files WHAT DIR PATH...: each PATH exists under DIR.
expect_files() {
  local what=$1 dir=$2 p
  shift 2
  for p in "$@"; do [ -e "$dir/$p" ] || fail "$what: $dir/$p missing"; done
}

# without_checkout COMMAND...: runs COMMAND with the checkout and the build directory hidden
# (an empty tmpfs over each, in a mount namespace of its own: root, unshare -m), so that
# nothing the installed files do can reach them. Fails if that cannot be done.
without_checkout() {
  unshare -m --propagation private bash -c '
    for d in "$1" "$0"; do mount -t tmpfs -o size=1m cdds-hidden "$d" || exit 125; done
    [ -z "$(ls -A "$0")" ] || exit 125
    shift; exec "$@"' "$repo" "$build" "$@"
}
without_checkout true ||
  fail "cannot hide the checkout (unshare -m and mount need root; the install tests run as root)"
