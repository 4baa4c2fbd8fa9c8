// Collects experience from N environments stepped in lock-step and trains a Td3 from a
// ReplayBuffer, following a TrainerConfig. Generic over env::Env (the wheelchair, Pendulum).
//
// One round = one episode in each environment. Per tick, the actions of all environments are
// computed as one batch (uniform random during start_steps, else the actor plus Gaussian noise
// of std-dev exploration_sigma(), clipped to [-1, 1], drawn in env order); the active
// environments step in parallel (OpenMP); then, in env order, the transitions enter the buffer
// (terminated and truncated kept apart) and the delayed collision reward is applied. Updates
// run per tick (per_step: one per new transition) or at the end of the round (per_episode).
//
// Cores: env stepping runs in an OpenMP parallel region of `threads` threads; updates run
// outside it, with the twin critics on two threads when `threads` >= 2 (Eigen::setNbThreads is
// set to `threads`; see Td3). The two phases alternate and never nest, so at most `threads`
// threads are busy at a time.
//
// Reproducibility: episode k (counted over all environments, env order within a round) resets
// with derive_seed(seed, k); the exploration noise has its own generator. Checkpoints are taken
// between rounds, where no episode is in flight, so visit() plus the Td3's and the buffer's
// visit() are enough for a bit-identical resume.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "cdds/core/rng.hpp"
#include "cdds/core/state_visitor.hpp"
#include "cdds/env/env.hpp"
#include "cdds/rl/replay_buffer.hpp"
#include "cdds/rl/td3.hpp"
#include "cdds/rl/trainer_config.hpp"

namespace cdds::rl {

struct EpisodeStats {
  int64_t episode = 0;        // global index of the episode
  int64_t env_steps = 0;      // env steps of the whole run at the end of the round
  double ret = 0;             // undiscounted return (rewards as returned by the env)
  int length = 0;             // steps
  bool terminated = false;    // ended in a terminal state (else truncated)
  std::vector<double> extras_mean;  // per-episode means of StepResult::extras (extra_names())
  double critic_loss = 0;     // mean over the round's updates (NaN without updates)
  double actor_loss = 0;      // mean over the round's actor steps (NaN without)
  double mean_q = 0;          // mean over the round's updates of the batch-mean Q1
  double sigma = 0;           // exploration std-dev at the end of the round
  double updates_per_s = 0;   // update throughput of the round (0 without updates)
};

class Trainer {
 public:
  Trainer(const TrainerConfig& config, std::vector<std::unique_ptr<env::Env>> envs, Td3& td3,
          ReplayBuffer& buffer, uint64_t seed);

  // Plays one episode in each environment and runs the schedule's updates; one EpisodeStats
  // per environment, in env order.
  std::vector<EpisodeStats> run_round();
  // True once total_steps or total_episodes (when non-zero) is reached.
  bool finished() const;

  // Counters and the exploration generator, under "trainer/".
  void visit(StateVisitor& v);

  int64_t episodes() const { return episodes_; }
  int64_t env_steps() const { return env_steps_; }
  int64_t updates() const { return updates_; }
  double sigma() const { return exploration_sigma(config_, env_steps_); }
  const TrainerConfig& config() const { return config_; }
  int threads() const { return threads_; }

 private:
  struct Accum {
    double critic = 0, actor = 0, q = 0;
    int64_t n = 0, n_actor = 0;
    double seconds = 0;
  };
  void run_updates(int64_t count, Accum& acc);
  void apply_delayed_reward(int env_index, float terminal_reward);

  TrainerConfig config_;
  std::vector<std::unique_ptr<env::Env>> envs_;
  Td3& td3_;
  ReplayBuffer& buffer_;
  uint64_t seed_;
  int threads_;
  Rng noise_rng_;
  int64_t episodes_ = 0, env_steps_ = 0, updates_ = 0;
  // Per-round workspaces.
  Eigen::MatrixXf obs_, act_;
  std::vector<env::StepResult> results_;
  std::vector<std::vector<int64_t>> recent_;  // per env: buffer indices of its last n transitions
  std::vector<int> recent_count_;
};

struct EvalResult {
  double mean_return = 0;        // mean over the episodes
  std::vector<double> returns;   // one per episode
  std::vector<int> lengths;      // steps per episode
  int terminated = 0;            // episodes that ended in a terminal state (collisions)
  std::vector<double> extras_mean;  // means of StepResult::extras over every step of every episode
};

// Runs `episodes` episodes with the deterministic actor (no noise); episode e resets with
// derive_seed(seed, e).
EvalResult evaluate(env::Env& env, const Td3& td3, int episodes, uint64_t seed);

}  // namespace cdds::rl
