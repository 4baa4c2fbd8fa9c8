#!/usr/bin/env bash
# The main job: installs missing dependencies, builds cdds (Release), trains configs/default.yaml,
# evaluates the trained policy against VFH+ and bare driving (brs) on worlds/eval, and prints the
# table and the path of the report. It evaluates the final actor (actor.h5), as policies/README.md
# ships it: with configs/default.yaml it did better over seeds than best_actor.h5 (docs/training.md).
# Usage: tools/run.sh [--short] [--config FILE] [--out DIR] [--runs N]
#   --short   a 20,000-step version of the training run (about a minute), to try the pipeline
set -euo pipefail
cd "$(dirname "$0")/.."
config=configs/default.yaml
out=""
runs=10
train_args=()
while [ $# -gt 0 ]; do
  case "$1" in
    --short) train_args+=(--set train.total_steps=20000); shift ;;
    --config) config="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --runs) runs="$2"; shift 2 ;;
    -h|--help) sed -n '2,7p' "$0"; exit 0 ;;
    *) echo "run.sh: error: unknown argument $1 (see --help)" >&2; exit 2 ;;
  esac
done
[ -n "$out" ] || out="runs/$(basename "$config" .yaml)-$(date +%Y%m%d-%H%M%S)"

tools/build.sh
build/cdds train --config "$config" --out "$out" "${train_args[@]}"
build/cdds eval --controllers cdds,vfh,brs --policy "$out/actor.h5" --runs "$runs" \
  --out "$out/eval"
echo
cat "$out/eval/table.md"
echo
echo "report: $out/eval/report.html"
