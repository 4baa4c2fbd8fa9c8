// Twin Delayed DDPG (Fujimoto et al. 2018) on nn::Mlp networks. Td3::update is the reference
// update (TD3.py) in its order of operations; everything it needs is preallocated on the first
// call, so later updates with the same batch size allocate nothing (beyond what Eigen's GEMM
// allocates itself for packing blocks larger than its 128 kB stack limit).
//
// Threads: with Eigen::nbThreads() >= 2, update() runs on two threads in one OpenMP region: the
// twin critics (target forward passes, loss terms, Adam steps and soft updates) side by side,
// the actor's passes on the batch's two halves and its step on the parameters' two halves, with
// a wait only where one side reads what the other wrote. Every product inside update() is
// single-threaded (update() sets Eigen to one thread and restores the setting on return),
// because Eigen's GEMM threading synchronises by busy-waiting, which collapses when the cores
// are shared.
// One thread and two give the same bits (tested).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <limits>

#include "cdds/core/rng.hpp"
#include "cdds/core/state_visitor.hpp"
#include "cdds/nn/adam.hpp"
#include "cdds/nn/mlp.hpp"
#include "cdds/rl/networks_config.hpp"
#include "cdds/rl/replay_buffer.hpp"
#include "cdds/rl/td3_config.hpp"
#include "cdds/rl/td3_losses.hpp"

namespace cdds::rl {

struct UpdateStats {
  double critic_loss = 0;  // MSE(Q1, y) + MSE(Q2, y) before the critic step
  double actor_loss = std::numeric_limits<double>::quiet_NaN();  // -mean Q1(s, actor(s)); NaN if
                                                                 // this update had no actor step
  double mean_q = 0;       // batch mean of Q1(s, a) before the critic step
  bool actor_updated = false;  // this update ran the delayed actor step and the soft updates
};

// Wall time (s) of update()'s phases, summed over the updates made while a Td3 had it
// (Td3::set_profile; cdds bench td3 --profile). With two threads the times are thread 0's,
// each phase's waits for thread 1 included.
struct Td3Profile {
  double sampling = 0;     // update(ReplayBuffer&): copying the sampled columns
  double target = 0;       // steps 1-2: target action and clipped double-Q target
  double critic = 0;       // step 3: both critics' forward and backward passes
  double critic_adam = 0;  // step 3: gradient clipping and both critics' Adam steps
  double actor = 0;        // step 4: the actor's loss and gradient through Q1
  double actor_adam = 0;   // step 4: the actor's Adam step and the three soft updates
  int64_t updates = 0;     // updates timed
  int64_t actor_updates = 0;  // of which ran step 4
};

class Td3 {
 public:
  // Initialises the actor and both critics from `seed` (targets are copies); the target policy
  // smoothing noise draws from its own generator derived from `seed`.
  Td3(const Td3Config& config, const NetworksConfig& nets, int obs_dim, int act_dim, uint64_t seed);

  // Deterministic actor output in [-1, 1]^act_dim for one observation.
  Eigen::VectorXf act(const Eigen::VectorXf& obs) const;
  // The same for a batch (obs_dim x n) into out (act_dim x n).
  void act_batch(const Eigen::MatrixXf& obs, Eigen::MatrixXf& out) const;

  // One TD3 iteration on a sampled batch.
  UpdateStats update(const Batch& batch);
  // The same on a batch of config().batch_size sampled from `buffer` (ReplayBuffer::sample's
  // batch), its columns copied on the threads that first read them.
  UpdateStats update(ReplayBuffer& buffer);
  // Steps 1-2 of update(): the smoothed target action (kept, see last_target_action()) and the
  // clipped double-Q target y (1 x batch). Draws the smoothing noise; public for tests.
  void compute_target(const Batch& batch, Eigen::Matrix<float, 1, Eigen::Dynamic>& y);
  const Eigen::MatrixXf& last_target_action() const { return next_act_; }

  const nn::Mlp& actor() const { return actor_; }
  const nn::Mlp& critic1() const { return q1_; }
  const nn::Mlp& critic2() const { return q2_; }
  const nn::Mlp& actor_target() const { return actor_target_; }
  const nn::Mlp& critic1_target() const { return q1_target_; }
  const nn::Mlp& critic2_target() const { return q2_target_; }
  const Td3Config& config() const { return config_; }
  const NetworksConfig& networks() const { return nets_; }
  int64_t iterations() const { return iterations_; }
  // Times every following update() into *profile (nullptr: no timing, the default).
  void set_profile(Td3Profile* profile) { profile_ = profile; }

  // Every network and target (per layer), the Adam moments and steps, the iteration counter and
  // the smoothing-noise generator, under "td3/".
  void visit(StateVisitor& v);

  // Multiply-adds of one average iteration (critic step every time, actor step every
  // policy_delay-th) at `batch_size`, counting the matrix products this implementation runs.
  static int64_t iteration_macs(const NetworksConfig& nets, int policy_delay, int batch_size);

 private:
  void soft_update(const nn::Mlp& net, nn::Mlp& target) const;
  // The same over the parameters [begin, begin + count) only.
  void soft_update(const nn::Mlp& net, nn::Mlp& target, Eigen::Index begin,
                   Eigen::Index count) const;
  UpdateStats update(const Batch& batch, const ReplayBuffer* from);
  // update()'s pieces: the target policy noise for n columns (in column order); the target
  // action of the columns [begin, begin + cols) as column block p; the target critic of `side`
  // (0: Q1', 1: Q2'); y from both.
  void draw_target_noise(Eigen::Index n);
  void target_action(const Batch& b, int p, Eigen::Index begin, Eigen::Index cols);
  void target_q(int side, const Batch& b);
  void target_y(const Batch& b, Eigen::Matrix<float, 1, Eigen::Dynamic>& y) const;

  Td3Config config_;
  NetworksConfig nets_;
  int obs_dim_, act_dim_;
  nn::Mlp actor_, actor_target_;
  nn::Mlp q1_, q2_, q1_target_, q2_target_;
  nn::Adam actor_opt_, q1_opt_, q2_opt_;
  Rng noise_rng_;
  int64_t iterations_ = 0;
  Td3Profile* profile_ = nullptr;
  // Workspaces of update().
  nn::MlpCache target_actor_cache_, target_q1_cache_, target_q2_cache_;
  Eigen::MatrixXf next_act_, target_noise_;
  Eigen::VectorXd target_uniforms_;  // target_noise_'s draws (draw_target_noise)
  Eigen::Matrix<float, 1, Eigen::Dynamic> y_, y2_;  // y2_: thread 1's copy
  Batch batch_;  // update(ReplayBuffer&)'s batch
  LossWork<float> work_;
  struct Part {  // one column block of the batch in the actor passes
    Eigen::MatrixXf obs;
    LossWork<float> work;
    Eigen::VectorXf grads;
  };
  Part part_[2];
  Eigen::VectorXf no_grads_;
  // Workspace of act() / act_batch() (not part of the state).
  mutable nn::MlpCache act_cache_;
  mutable Eigen::MatrixXf act_in_;
};

}  // namespace cdds::rl
