# The first pass's default (docs/training.md, run f13; the policy shipped until the third pass
# was its seed-2 run, f14): the open 10 x 10 m room with random boxes only, no jerk penalty,
# 300k steps (about 3.5 min on one thread). Kept to reproduce those results and as the base of
# configs/doors.yaml; configs/default.yaml adds corridors, a jerk penalty and slower learning.
seed: 1
env:
  world: ../worlds/train/open_boxes.yaml
  max_steps: 500
  observation: {bins: 21}
  reward: {k_c: 10, d_s: 0.1, alpha: 0.25, beta: 2, theta: 2, k_v: 0.15, epsilon: 0.15,
           k_omega: 1}
  user:
    mix: {wanderer: 0, pilot: 1}
networks:
  preset: small
  actor: {hidden: [128, 128]}
  critic: {hidden: [128, 128]}
td3:
  gamma: 0.97
  tau: 0.005
  batch_size: 128
  actor_lr: 1.0e-3
  critic_lr: 1.0e-3
train:
  schedule: per_step
  start_steps: 5000
  warmup: 5000
  exploration: {sigma_start: 0.3, sigma_end: 0.05, decay_steps: 150000}
  delayed_reward: {n: 10, shape: linear}
  total_steps: 300000
  total_episodes: 0
  buffer_capacity: 1000000
  threads: 1
evaluation: {every: 25, episodes: 10, final_episodes: 20}
checkpoint: {every: 50}
