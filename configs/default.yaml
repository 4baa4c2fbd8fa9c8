# What we recommend (docs/training.md has the runs behind every choice, "Fourth pass" the last):
# - worlds: an open 10 x 10 m room with random boxes kept 0.6 m off the pilot user's route
#   (worlds/train/open_boxes.yaml, weight 3), so that following the user is usually right and the
#   policy learns to deviate only near obstacles (in the paper's maze the pilot heads through walls
#   and the policy learned to ignore it); a serpentine of 1.6-2.2 m corridors with six turns
#   (worlds/train/corridors_turns.yaml, weight 1); 0.95 m hallways with doors
#   (worlds/train/hallway_doors.yaml, weight 0.5);
# - a reward that pays for following rather than for staying alive (small alpha, larger
#   beta/theta, epsilon 0.15, K_c 10 spread over the last 10 steps), a safety distance d_s of
#   3 cm (at 10 cm, passing a 0.81 m door, 5.5 cm a side, is penalised), and a jerk
#   penalty (k_jerk 0.02, Eq. 9 per step);
# - gamma 0.97; small networks, one update per environment step at lr 3e-4, 1M steps (about 6
#   min alone on the two cores of an AVX-512 machine with ordered products, 13 min with Eigen's
#   on an AVX2 one; 600k passed the corridor doors less often), exploration noise 0.3 -> 0.02
#   over the first 300k steps;
# - deployed (not trained) with a low-pass filter on the commands that fades out near obstacles
#   and a proximity arbitration that hands the joystick through with nothing within 1.5 m and
#   gives the actor a share rising linearly to 1 at contact (trained with either, the policies
#   came out jerkier), and last a footprint guard that remembers what left the LiDAR's view and
#   keeps the footprint 3 cm off it ("Sixth pass": no collisions left in the evaluation;
#   "Seventh pass": the arbitration's share, chosen on the validation worlds over five seeds,
#   relies on the guard; "Thirteenth pass": the guard also keeps the footprint where the chair
#   has been or the LiDAR has seen through, so that a turn cannot swing its rear into an unseen
#   corner).
seed: 1
env:
  worlds:
    - {file: ../worlds/train/open_boxes.yaml, weight: 3, overrides: [random_boxes.clearance_route=0.6]}
    - {file: ../worlds/train/corridors_turns.yaml, weight: 1}
    - {file: ../worlds/train/hallway_doors.yaml, weight: 0.5}
  max_steps: 500
  observation: {bins: 21}
  reward: {k_c: 10, d_s: 0.03, alpha: 0.25, beta: 2, theta: 2, k_v: 0.15, epsilon: 0.15,
           k_omega: 1, k_jerk: 0.02}
  user:
    mix: {wanderer: 0, pilot: 1}
networks:
  preset: small
  products: ordered              # summed in one order, AVX-512 where the CPU has it: there 1.6x
                                 # the speed of `eigen`, which policies/cdds_default.h5 was
                                 # trained with (docs/td3.md "Ordered products", docs/training.md
                                 # "Fifteenth pass")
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
  total_steps: 1000000
  total_episodes: 0
  buffer_capacity: 1000000
  threads: 2                     # 1 and 2 train the same weights; 2 is 1.4x faster alone
                                 # (docs/td3.md); give --threads 1 to two runs at once
evaluation: {every: 25, episodes: 10, final_episodes: 20}
checkpoint: {every: 50, snapshot_every: 50000}   # snapshots/ for tools/select_actor.sh
deploy:
  output_filter: 0.8             # alpha of the commands' low-pass filter
  output_filter_fade_range: 1.0  # m: the filter fades out below this nearest LiDAR range
  arbitration: {full_range: 0.0, free_range: 1.5}   # m: the actor's share 1 -> 0 between them
  guard: {horizon: 0.1, margin: 0.03, memory: 2.0,  # s held before braking, m kept, m remembered
          backup_after: 0.3, backup_distance: 0.3, backup_speed: 0.25,  # held s, m, m/s back
          seen_only: true, start_free: 0.6}  # only where seen or been; m free at the start
