#!/usr/bin/env bash
# TD3 on Pendulum-v1 with the RL Zoo hyper-parameters (rl-baselines3-zoo, hyperparams/td3.yml):
# 20,000 steps, gamma 0.98, learning rate 1e-3, 400-300 networks, batch 256, 10,000 learning
# starts (uniform random actions, no updates before), Gaussian exploration sigma 0.1, one update
# per step, buffer 200,000; TD3 defaults otherwise (tau 0.005, policy delay 2, target noise
# 0.2 clipped at 0.5). The RL Zoo reports -152 +- 90 for TD3 there; the target is a mean over
# seeds >= -200. Each seed is evaluated on 10 deterministic episodes.
#
# usage: tools/bench_pendulum_zoo.sh [CDDS_BINARY] [SEEDS...]   (default: build/cdds, seeds 1-5)
# Not part of ctest: it takes minutes (each seed runs 10,000 updates of batch 256).
# Its anchor is the RL Zoo's published return, not a run: nothing here loads OpenBLAS (cdds does
# not link it), so OPENBLAS_CORETYPE and OPENBLAS_L2_SIZE, which some machines set, touch none of
# these figures; cdds runs in the environment the script was started with, and the first line
# says so.
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
cdds="${1:-$here/build/cdds}"
shift || true
seeds=("$@")
[ ${#seeds[@]} -eq 0 ] && seeds=(1 2 3 4 5)
[ -x "$cdds" ] || { echo "bench_pendulum_zoo.sh: no cdds binary at $cdds" >&2; exit 2; }

cfg="$(mktemp --suffix=.yaml)"
trap 'rm -f "$cfg"' EXIT
cat > "$cfg" <<'YAML'
td3:
  gamma: 0.98
  actor_lr: 0.001
  critic_lr: 0.001
  batch_size: 256
networks:
  preset: small
  actor: {hidden: [400, 300]}
  critic: {hidden: [400, 300], action_layer: 0, action_input: concat}
train:
  schedule: per_step
  start_steps: 10000
  warmup: 10000
  exploration: {sigma_start: 0.1, sigma_end: 0.1}
  total_steps: 20000
  buffer_capacity: 200000
  threads: 1
YAML

guards=""
for v in OPENBLAS_CORETYPE OPENBLAS_L2_SIZE; do [ -z "${!v+x}" ] || guards+=" $v=${!v}"; done
echo "anchor: the RL Zoo's published TD3 return (-152 +- 90), not run here; no OpenBLAS is loaded (cdds ran with${guards:- neither OPENBLAS_CORETYPE nor OPENBLAS_L2_SIZE set})"
echo
echo "| seed | eval mean (10 ep) | eval std | train time (s) |"
echo "|-----:|------------------:|---------:|---------------:|"
results=()
for s in "${seeds[@]}"; do
  line="$("$cdds" bench pendulum --config "$cfg" --seed "$s" --eval-episodes 10)"
  mean="$(sed -n 's/.*eval_mean \([-0-9.]*\).*/\1/p' <<<"$line")"
  std="$(sed -n 's/.*eval_std \([-0-9.]*\).*/\1/p' <<<"$line")"
  sec="$(sed -n 's/.*time \([0-9.]*\) s.*/\1/p' <<<"$line")"
  echo "| $s | $mean | $std | $sec |"
  results+=("$mean")
done
printf '%s\n' "${results[@]}" | awk '
  { x[NR] = $1; m += $1 }
  END {
    m /= NR
    for (i = 1; i <= NR; ++i) v += (x[i] - m) * (x[i] - m)
    sd = 0
    if (NR > 1) sd = sqrt(v / (NR - 1))
    verdict = "FAIL"
    if (m >= -200) verdict = "PASS"
    printf "mean over %d seeds: %.1f +- %.1f (RL Zoo TD3: -152 +- 90; target >= -200): %s\n", NR, m, sd, verdict
    if (m >= -200) exit 0
    exit 1
  }'
