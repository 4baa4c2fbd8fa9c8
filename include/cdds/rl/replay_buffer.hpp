// A fixed-capacity ring of transitions in structure-of-arrays float storage: one column-major
// (dim x capacity) matrix each for observations, actions and next observations, and one row each
// for rewards and not_done, so a transition costs (2 obs_dim + act_dim + 2) * 4 bytes and adding
// one allocates nothing. Sampling is uniform with replacement from a seeded generator, as the
// reference TD3.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "cdds/core/rng.hpp"
#include "cdds/core/state_visitor.hpp"

namespace cdds::rl {

// A sampled mini-batch, one column per transition. Its storage is reused from call to call.
struct Batch {
  Eigen::MatrixXf obs;       // obs_dim x batch
  Eigen::MatrixXf act;       // act_dim x batch, in [-1, 1]
  Eigen::RowVectorXf reward; // 1 x batch
  Eigen::MatrixXf next_obs;  // obs_dim x batch
  Eigen::RowVectorXf not_done;  // 1 x batch: 0 if the transition terminated the episode, else 1
                                // (a time-limit truncation is not terminal: 1)
};

class ReplayBuffer {
 public:
  static constexpr int64_t kDefaultCapacity = 1000000;  // transitions

  ReplayBuffer(int obs_dim, int act_dim, int64_t capacity, uint64_t seed);

  // Stores one transition, overwriting the oldest once full; returns its index (for add_reward).
  // `terminated` sets not_done = 0; `truncated` (time limit) leaves not_done = 1 and is accepted
  // only so that callers pass both flags explicitly.
  int64_t add(const Eigen::Ref<const Eigen::VectorXf>& obs,
              const Eigen::Ref<const Eigen::VectorXf>& act, float reward,
              const Eigen::Ref<const Eigen::VectorXf>& next_obs, bool terminated, bool truncated);
  // Adds `delta` to the reward stored at `index` (the delayed collision reward).
  void add_reward(int64_t index, float delta);

  // Fills `out` with `batch_size` transitions drawn uniformly with replacement; size() > 0.
  // The indices are drawn in order; the copies are shared among `threads` threads (the same
  // batch for any number).
  void sample(int batch_size, Batch& out, int threads = 1);
  // sample() in two steps, for a caller that copies from its own threads: draw() sizes `out` and
  // draws the indices, gather() copies columns [begin, end) of them (disjoint ranges may be
  // gathered side by side; together they give sample()'s batch).
  void draw(int batch_size, Batch& out);
  void gather(Batch& out, int begin, int end) const;

  int64_t size() const { return size_; }
  int64_t capacity() const { return capacity_; }
  int obs_dim() const { return obs_dim_; }
  int act_dim() const { return act_dim_; }
  // Bytes held by the transition storage.
  int64_t storage_bytes() const;
  float reward(int64_t index) const { return reward_[index]; }
  float not_done(int64_t index) const { return not_done_[index]; }
  Eigen::Ref<const Eigen::VectorXf> obs(int64_t index) const { return obs_.col(index); }

  // Counters, sampling generator, and the filled part of every array, under "replay/".
  void visit(StateVisitor& v);

 private:
  int obs_dim_, act_dim_;
  int64_t capacity_;
  int64_t size_ = 0;  // filled transitions
  int64_t next_ = 0;  // index the next add() writes
  Eigen::MatrixXf obs_, act_, next_obs_;
  Eigen::RowVectorXf reward_, not_done_;
  Rng rng_;
  std::vector<int64_t> picks_;  // sample()'s indices
};

}  // namespace cdds::rl
