# The third pass's default (docs/training.md, "Third pass"): an open room with boxes kept 0.6 m
# off the pilot's route (3 episodes in 4) and a serpentine of corridors (1 in 4), a jerk penalty,
# 600k steps; deployed as configs/default.yaml. configs/default.yaml adds hallways with doors and
# a smaller safety distance. The weights of the policy shipped before the fourth pass.
seed: 1
env:
  worlds:
    - {file: ../worlds/train/open_boxes.yaml, weight: 3, overrides: [random_boxes.clearance_route=0.6]}
    - {file: ../worlds/train/corridors_turns.yaml, weight: 1}
  max_steps: 500
  observation: {bins: 21}
  reward: {k_c: 10, d_s: 0.1, alpha: 0.25, beta: 2, theta: 2, k_v: 0.15, epsilon: 0.15,
           k_omega: 1, k_jerk: 0.02}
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
  actor_lr: 3.0e-4
  critic_lr: 3.0e-4
train:
  schedule: per_step
  start_steps: 5000
  warmup: 5000
  exploration: {sigma_start: 0.3, sigma_end: 0.02, decay_steps: 300000}
  delayed_reward: {n: 10, shape: linear}
  total_steps: 600000
  total_episodes: 0
  buffer_capacity: 1000000
  threads: 1
evaluation: {every: 25, episodes: 10, final_episodes: 20}
checkpoint: {every: 50}
deploy:
  output_filter: 0.8             # alpha of the commands' low-pass filter
  output_filter_fade_range: 1.0  # m: the filter fades out below this nearest LiDAR range
  arbitration: {full_range: 0.8, free_range: 1.5}   # m: the actor's share 1 -> 0 between them
