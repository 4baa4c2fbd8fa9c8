#include "cdds/rl/replay_buffer.hpp"

#include <omp.h>

#include <cassert>

#include "cdds/core/error.hpp"

namespace cdds::rl {

ReplayBuffer::ReplayBuffer(int obs_dim, int act_dim, int64_t capacity, uint64_t seed)
    : obs_dim_(obs_dim), act_dim_(act_dim), capacity_(capacity), rng_(seed) {
  assert(capacity > 0 && obs_dim > 0 && act_dim > 0);
  obs_.setZero(obs_dim, capacity);
  act_.setZero(act_dim, capacity);
  next_obs_.setZero(obs_dim, capacity);
  reward_.setZero(capacity);
  not_done_.setZero(capacity);
}

int64_t ReplayBuffer::add(const Eigen::Ref<const Eigen::VectorXf>& obs,
                          const Eigen::Ref<const Eigen::VectorXf>& act, float reward,
                          const Eigen::Ref<const Eigen::VectorXf>& next_obs, bool terminated,
                          bool truncated) {
  (void)truncated;  // a time-limit truncation bootstraps like any non-terminal step
  const int64_t i = next_;
  obs_.col(i) = obs;
  act_.col(i) = act;
  reward_[i] = reward;
  next_obs_.col(i) = next_obs;
  not_done_[i] = terminated ? 0.f : 1.f;
  next_ = (next_ + 1) % capacity_;
  if (size_ < capacity_) ++size_;
  return i;
}

void ReplayBuffer::add_reward(int64_t index, float delta) {
  assert(index >= 0 && index < size_);
  reward_[index] += delta;
}

void ReplayBuffer::sample(int batch_size, Batch& out, int threads) {
  draw(batch_size, out);
  // Random columns of a buffer of up to 1M transitions: each copy waits on memory, and two
  // threads wait side by side.
#pragma omp parallel num_threads(threads) if (threads > 1)
  {
    const int t = omp_get_thread_num(), nt = omp_get_num_threads();
    gather(out, batch_size * t / nt, batch_size * (t + 1) / nt);
  }
}

void ReplayBuffer::draw(int batch_size, Batch& out) {
  assert(size_ > 0);
  out.obs.resize(obs_dim_, batch_size);
  out.act.resize(act_dim_, batch_size);
  out.reward.resize(batch_size);
  out.next_obs.resize(obs_dim_, batch_size);
  out.not_done.resize(batch_size);
  picks_.resize(static_cast<size_t>(batch_size));
  for (int64_t& i : picks_) i = static_cast<int64_t>(rng_.below(static_cast<uint64_t>(size_)));
}

void ReplayBuffer::gather(Batch& out, int begin, int end) const {
  assert(end <= static_cast<int>(picks_.size()));
  for (int j = begin; j < end; ++j) {
    const int64_t i = picks_[static_cast<size_t>(j)];
    out.obs.col(j) = obs_.col(i);
    out.act.col(j) = act_.col(i);
    out.reward[j] = reward_[i];
    out.next_obs.col(j) = next_obs_.col(i);
    out.not_done[j] = not_done_[i];
  }
}

int64_t ReplayBuffer::storage_bytes() const {
  return int64_t(sizeof(float)) * capacity_ * (2 * obs_dim_ + act_dim_ + 2);
}

void ReplayBuffer::visit(StateVisitor& v) {
  int64_t counters[3] = {capacity_, size_, next_};
  v.int64s("replay/counters", counters, 3);
  if (v.reading()) {
    if (counters[0] != capacity_ || counters[1] < 0 || counters[1] > capacity_ ||
        counters[2] < 0 || counters[2] >= capacity_)
      throw InputError("replay/counters: capacity " + std::to_string(counters[0]) +
                       " does not match the configured " + std::to_string(capacity_));
    size_ = counters[1];
    next_ = counters[2];
  }
  Rng::State s = rng_.state();
  v.uint64s("replay/rng", s.data(), s.size());
  if (v.reading()) rng_.set_state(s);
  const size_t n = static_cast<size_t>(size_);
  v.floats("replay/obs", obs_.data(), n * obs_dim_);
  v.floats("replay/act", act_.data(), n * act_dim_);
  v.floats("replay/reward", reward_.data(), n);
  v.floats("replay/next_obs", next_obs_.data(), n * obs_dim_);
  v.floats("replay/not_done", not_done_.data(), n);
}

}  // namespace cdds::rl
