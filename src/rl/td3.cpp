#include "cdds/rl/td3.hpp"

#include <algorithm>
#include <chrono>

#include <Eigen/Core>
#include <omp.h>

namespace cdds::rl {

Td3::Td3(const Td3Config& config, const NetworksConfig& nets, int obs_dim, int act_dim,
         uint64_t seed)
    : config_(config),
      nets_(nets),
      obs_dim_(obs_dim),
      act_dim_(act_dim),
      actor_(nets.actor),
      actor_target_(nets.actor),
      q1_(nets.critic),
      q2_(nets.critic),
      q1_target_(nets.critic),
      q2_target_(nets.critic),
      actor_opt_(config.actor_adam, actor_.params().size()),
      q1_opt_(config.critic_adam, q1_.params().size()),
      q2_opt_(config.critic_adam, q2_.params().size()),
      noise_rng_(derive_seed(seed, 1)) {
  Rng init_rng(derive_seed(seed, 0));
  actor_.init(init_rng);
  q1_.init(init_rng);
  q2_.init(init_rng);
  actor_target_.params() = actor_.params();
  q1_target_.params() = q1_.params();
  q2_target_.params() = q2_.params();
}

Eigen::VectorXf Td3::act(const Eigen::VectorXf& obs) const {
  act_in_ = obs;
  return actor_.forward(act_in_, nullptr, act_cache_).col(0);
}

void Td3::act_batch(const Eigen::MatrixXf& obs, Eigen::MatrixXf& out) const {
  out = actor_.forward(obs, nullptr, act_cache_);
}

namespace {

// The update's threading, and all of it. One OpenMP parallel region of two threads runs a whole
// iteration: a region's start and end cost about 3 us on a 2-core machine, a barrier about 1,
// and an iteration at 128-128 and batch 128 takes about 230. Inside it, thread 0 and thread 1
// take their sides in each phase and wait for each other only where one reads what the other
// wrote. Each side writes only its own outputs and every product is single-threaded, so one
// thread (each phase's sides one after the other, in order) gives the same bits. The split is
// by thread number, so that a network's data stays in the cache of the core that last wrote it.
class Pair {
 public:
  Pair(int thread, bool two) : thread_(thread), two_(two) {}
  bool first() const { return thread_ == 0; }
  // first() on thread 0 and second() on thread 1; one after the other on one thread.
  template <class F, class G>
  void sides(F&& first, G&& second) const {
    if (two_) {
      if (thread_ == 0) first();
      else second();
    } else {
      first();
      second();
    }
  }
  // block(part, begin, cols) on the batch's two column blocks, always cut the same way
  // ([0, n/2) and [n/2, n)): block 0 on thread 0, block 1 on thread 1.
  template <class F>
  void halves(Eigen::Index n, F&& block) const {
    sides([&] { block(0, Eigen::Index(0), n / 2); }, [&] { block(1, n / 2, n - n / 2); });
  }
  // range(begin, count) on the two halves of n parameters, cut at a multiple of
  // Adam::kRangeAlign so that each half's elementwise loops give the whole's bits.
  template <class F>
  void aligned_halves(Eigen::Index n, F&& range) const {
    const Eigen::Index cut = (n / 2) / nn::Adam::kRangeAlign * nn::Adam::kRangeAlign;
    sides([&] { range(Eigen::Index(0), cut); }, [&] { range(cut, n - cut); });
  }
  // Each thread waits until the other has arrived (nothing with one thread).
  void wait() const {
    if (two_) {
#pragma omp barrier
    }
  }

 private:
  int thread_;
  bool two_;
};

// body(pair) on two threads side by side when `two`, else on this one.
template <class Body>
void with_pair(bool two, Body&& body) {
  if (!two) {
    body(Pair(0, false));
    return;
  }
#pragma omp parallel num_threads(2)
  body(Pair(omp_get_thread_num(), omp_get_num_threads() > 1));
}

// Adds the time since the last lap to *slot when profiling (profile != nullptr). Inside a Pair
// only thread 0 laps: with two threads the phases are thread 0's, its waits included.
class PhaseClock {
 public:
  explicit PhaseClock(bool on) : on_(on) {
    if (on_) last_ = std::chrono::steady_clock::now();
  }
  void lap(const Pair& pair, double* slot) {
    if (pair.first()) lap(slot);
  }
  void lap(double* slot) {
    if (!on_) return;
    const auto now = std::chrono::steady_clock::now();
    *slot += std::chrono::duration<double>(now - last_).count();
    last_ = now;
  }

 private:
  bool on_;
  std::chrono::steady_clock::time_point last_;
};

}  // namespace

void Td3::compute_target(const Batch& b, Eigen::Matrix<float, 1, Eigen::Dynamic>& y) {
  const int eigen_threads = Eigen::nbThreads();
  Eigen::setNbThreads(1);
  draw_target_noise(b.next_obs.cols());
  with_pair(eigen_threads > 1, [&](const Pair& pair) {
    pair.halves(b.next_obs.cols(), [&](int p, Eigen::Index begin, Eigen::Index cols) {
      target_action(b, p, begin, cols);
    });
    pair.wait();
    pair.sides([&] { target_q(0, b); }, [&] { target_q(1, b); });
    pair.wait();
  });
  target_y(b, y);
  Eigen::setNbThreads(eigen_threads);
}

void Td3::draw_target_noise(Eigen::Index n) {
  // The uniforms of normal()'s Box-Muller transform, in its order; the transform itself runs in
  // target_action(), on the thread of each column block (a log and a cos per element).
  target_uniforms_.resize(2 * act_dim_ * n);
  for (Eigen::Index k = 0; k < target_uniforms_.size(); k += 2) {
    target_uniforms_[k] = 1.0 - noise_rng_.uniform();
    target_uniforms_[k + 1] = noise_rng_.uniform();
  }
  target_noise_.resize(act_dim_, n);
  next_act_.resize(act_dim_, n);
}

void Td3::target_action(const Batch& b, int p, Eigen::Index begin, Eigen::Index cols) {
  const float noise_sigma = static_cast<float>(config_.target_noise);
  const float noise_clip = static_cast<float>(config_.noise_clip);
  for (Eigen::Index j = begin; j < begin + cols; ++j)
    for (Eigen::Index i = 0; i < act_dim_; ++i) {
      const Eigen::Index k = 2 * (j * act_dim_ + i);
      const double z = Rng::box_muller(target_uniforms_[k], target_uniforms_[k + 1]);
      target_noise_(i, j) = std::clamp(noise_sigma * static_cast<float>(z), -noise_clip, noise_clip);
    }
  if (cols == 0) return;
  part_[p].obs = b.next_obs.middleCols(begin, cols);
  auto a = next_act_.middleCols(begin, cols);
  a = actor_target_.forward(part_[p].obs, nullptr, part_[p].work.actor);
  a = (a + target_noise_.middleCols(begin, cols)).unaryExpr([](float x) {
    return std::clamp(x, -1.f, 1.f);
  });
}

void Td3::target_q(int side, const Batch& b) {
  if (side == 0) q1_target_.forward(b.next_obs, &next_act_, target_q1_cache_);
  else q2_target_.forward(b.next_obs, &next_act_, target_q2_cache_);
}

void Td3::target_y(const Batch& b, Eigen::Matrix<float, 1, Eigen::Dynamic>& y) const {
  const float gamma = static_cast<float>(config_.gamma);
  const auto& tq1 = target_q1_cache_.h.back();
  const auto& tq2 = target_q2_cache_.h.back();
  y.resize(b.reward.size());
  if (config_.target_min_weight >= 1.0) {
    y.array() = b.reward.array() + (b.not_done.array() * gamma) * tq1.array().min(tq2.array());
  } else {
    const float beta = static_cast<float>(config_.target_min_weight);
    y.array() = b.reward.array() + (b.not_done.array() * gamma) *
                                       (beta * tq1.array().min(tq2.array()) +
                                        (1.f - beta) * tq1.array().max(tq2.array()));
  }
}

UpdateStats Td3::update(const Batch& b) { return update(b, nullptr); }

UpdateStats Td3::update(ReplayBuffer& buffer) {
  buffer.draw(config_.batch_size, batch_);
  return update(batch_, &buffer);
}

// TD3.py's train() step for step; `from`, when given, gathers the batch's columns into `b`
// (drawn already) on the threads that first read them.
UpdateStats Td3::update(const Batch& b, const ReplayBuffer* from) {
  UpdateStats stats;
  ++iterations_;
  Td3Profile unused;
  Td3Profile& prof = profile_ != nullptr ? *profile_ : unused;
  PhaseClock clock(profile_ != nullptr);
  // With two or more Eigen threads the update runs on two (Pair); every product is then
  // single-threaded (Eigen's own GEMM threading busy-waits, which collapses on a shared machine).
  const bool twin = Eigen::nbThreads() > 1;
  const int eigen_threads = Eigen::nbThreads();
  Eigen::setNbThreads(1);
  const Eigen::Index n = b.obs.cols();
  const bool delayed = iterations_ % config_.policy_delay == 0;
  const bool clip = config_.max_grad_norm > 0;
  float mean_q = 0, loss1 = 0, loss2 = 0, part_loss[2] = {0.f, 0.f};
  draw_target_noise(n);
  if (delayed) actor_opt_.begin_step();  // the step counter; the step itself is below
  with_pair(twin, [&](const Pair& pair) {
    // 1. Target action a' = clip(actor'(s') + clip(noise), -1, 1) on the batch's two halves,
    //    each first gathering its half of the sampled columns.
    pair.halves(n, [&](int p, Eigen::Index begin, Eigen::Index cols) {
      if (from != nullptr) {
        from->gather(batch_, static_cast<int>(begin), static_cast<int>(begin + cols));
        if (p == 0) clock.lap(pair, &prof.sampling);
      }
      target_action(b, p, begin, cols);
    });
    pair.wait();
    // 2. y = r + gamma * not_done * min(Q1'(s', a'), Q2'(s', a')), the twin target critics
    //    side by side; each side then computes y itself (thread 1 into y2_, the same bits), so
    //    that neither critic's step below waits for the other's target critic.
    pair.sides([&] { target_q(0, b); }, [&] { target_q(1, b); });
    pair.wait();
    pair.sides([&] { target_y(b, y_); }, [&] { target_y(b, y2_); });
    clock.lap(pair, &prof.target);

    // 3. Critic step on MSE(Q1, y) + MSE(Q2, y): each critic's term and Adam step on its own
    //    thread (the terms are independent), joint gradient-norm clipping in between if set.
    //    Every policy_delay iterations the critics' soft updates (step 4's in TD3.py) follow
    //    their Adam steps on the same thread: the actor step does not change the critics.
    pair.sides(
        [&] { loss1 = critic_term_backward(q1_, b.obs, b.act, y_, work_.q1, work_.dq1, &mean_q); },
        [&] {
          loss2 = critic_term_backward(q2_, b.obs, b.act, y2_, work_.q2, work_.dq2,
                                       static_cast<float*>(nullptr));
        });
    clock.lap(pair, &prof.critic);
    if (clip) {
      pair.wait();
      if (pair.first()) nn::clip_grad_norm(q1_.grads(), q2_.grads(), config_.max_grad_norm);
      pair.wait();
    }
    pair.sides(
        [&] {
          q1_opt_.step(q1_.params(), q1_.grads());
          if (delayed) soft_update(q1_, q1_target_);
        },
        [&] {
          q2_opt_.step(q2_.params(), q2_.grads());
          if (delayed) soft_update(q2_, q2_target_);
        });
    clock.lap(pair, &prof.critic_adam);
    if (!delayed) return;

    // 4. Every policy_delay iterations: actor step on -mean Q1(s, actor(s)), then the actor's
    //    soft update. The batch's two halves contribute their parts of the loss and gradient,
    //    summed in a fixed order; Adam's step and the soft update run on the parameters' halves.
    pair.wait();  // the actor's passes read Q1's new weights
    pair.halves(n, [&](int p, Eigen::Index begin, Eigen::Index cols) {
      part_[p].grads.setZero(actor_.params().size());
      if (cols == 0) return;
      part_[p].obs = b.obs.middleCols(begin, cols);
      part_loss[p] =
          actor_term_backward<float>(actor_, q1_, part_[p].obs, n, part_[p].work, &part_[p].grads);
    });
    pair.wait();
    clock.lap(pair, &prof.actor);
    if (clip) {
      if (pair.first()) {
        actor_.grads() = part_[0].grads + part_[1].grads;
        nn::clip_grad_norm(actor_.grads(), no_grads_, config_.max_grad_norm);
      }
      pair.wait();
    }
    pair.aligned_halves(actor_.params().size(), [&](Eigen::Index begin, Eigen::Index count) {
      if (!clip)
        actor_.grads().segment(begin, count) =
            part_[0].grads.segment(begin, count) + part_[1].grads.segment(begin, count);
      actor_opt_.step_range(actor_.params(), actor_.grads(), begin, count);
      soft_update(actor_, actor_target_, begin, count);
    });
  });
  if (delayed) {
    clock.lap(&prof.actor_adam);
    ++prof.actor_updates;
    stats.actor_loss = double(part_loss[0]) + double(part_loss[1]);
    stats.actor_updated = true;
  }
  stats.critic_loss = double(loss1) + double(loss2);
  stats.mean_q = mean_q;
  ++prof.updates;
  Eigen::setNbThreads(eigen_threads);
  return stats;
}

void Td3::soft_update(const nn::Mlp& net, nn::Mlp& target) const {
  const float tau = static_cast<float>(config_.tau);
  target.params() = tau * net.params() + (1.f - tau) * target.params();
}

void Td3::soft_update(const nn::Mlp& net, nn::Mlp& target, Eigen::Index begin,
                      Eigen::Index count) const {
  const float tau = static_cast<float>(config_.tau);
  target.params().segment(begin, count) =
      tau * net.params().segment(begin, count) + (1.f - tau) * target.params().segment(begin, count);
}

namespace {

void visit_net(StateVisitor& v, const std::string& prefix, nn::Mlp& net) {
  for (int i = 0; i < net.num_layers(); ++i) {
    const std::string p = prefix + "/layer" + std::to_string(i);
    auto w = net.weight(i);
    v.floats(p + "/W", w.data(), static_cast<size_t>(w.size()));
    if (net.spec().side_dim > 0 && i == net.spec().side_layer) {
      auto ws = net.side_weight();
      v.floats(p + "/Ws", ws.data(), static_cast<size_t>(ws.size()));
    }
    auto b = net.bias(i);
    v.floats(p + "/b", b.data(), static_cast<size_t>(b.size()));
  }
}

}  // namespace

void Td3::visit(StateVisitor& v) {
  visit_net(v, "td3/actor", actor_);
  visit_net(v, "td3/actor_target", actor_target_);
  visit_net(v, "td3/critic1", q1_);
  visit_net(v, "td3/critic2", q2_);
  visit_net(v, "td3/critic1_target", q1_target_);
  visit_net(v, "td3/critic2_target", q2_target_);
  actor_opt_.visit(v, "td3/adam_actor");
  q1_opt_.visit(v, "td3/adam_critic1");
  q2_opt_.visit(v, "td3/adam_critic2");
  v.int64s("td3/iterations", &iterations_, 1);
  Rng::State s = noise_rng_.state();
  v.uint64s("td3/noise_rng", s.data(), s.size());
  if (v.reading()) noise_rng_.set_state(s);
}

int64_t Td3::iteration_macs(const NetworksConfig& nets, int policy_delay, int batch_size) {
  const nn::MlpSpec& a = nets.actor;
  const nn::MlpSpec& q = nets.critic;
  const int64_t actor_fwd = a.forward_macs();
  const int64_t critic_fwd = q.forward_macs();
  // Backward with parameter gradients: one product for dW per layer (and dWs), one for the input
  // gradient of every layer above the first.
  const int64_t critic_bwd = 2 * critic_fwd - int64_t(q.sizes[1]) * q.sizes[0];
  const int64_t actor_bwd = 2 * actor_fwd - int64_t(a.sizes[1]) * a.sizes[0];
  // Input-only backward of Q1 down to the layer the action joins (d Q / d a).
  int64_t q_to_action = int64_t(q.sizes[q.side_layer + 1]) * q.side_dim;
  for (int i = q.side_layer + 1; i < q.num_layers(); ++i) q_to_action += int64_t(q.sizes[i + 1]) * q.sizes[i];
  const int64_t critic_part = actor_fwd + 2 * critic_fwd + 2 * critic_fwd + 2 * critic_bwd;
  const int64_t actor_part = actor_fwd + critic_fwd + q_to_action + actor_bwd;
  return int64_t(batch_size) * (critic_part * policy_delay + actor_part) / policy_delay;
}

}  // namespace cdds::rl
