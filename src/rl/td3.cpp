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

// The update's threading, and all of it: first() on OpenMP thread 0 and second() on thread 1,
// side by side, when `two`; else one after the other in that order. Each writes only its own
// outputs, so the results are the same either way (every product inside is single-threaded).
// The split is by thread number, not OpenMP sections (which hand sections to whichever thread
// comes first), so that a network's data stays in the cache of the core that last wrote it.
template <class F, class G>
void side_by_side(bool two, F&& first, G&& second) {
  if (!two) {
    first();
    second();
    return;
  }
#pragma omp parallel num_threads(2)
  {
    const int thread = omp_get_thread_num();
    if (thread == 0) first();
    if (thread == 1 || (thread == 0 && omp_get_num_threads() < 2)) second();  // given 1 thread
  }
}

// block(0, begin, cols) and block(1, ...) over the batch's two column blocks, always cut the
// same way ([0, n/2) and [n/2, n)), side by side when `two`.
template <class F>
void by_halves(bool two, Eigen::Index n, F&& block) {
  side_by_side(two, [&] { block(0, Eigen::Index(0), n / 2); },
               [&] { block(1, n / 2, n - n / 2); });
}

// range(begin, count) over the two halves of n parameters, side by side when `two`, cut at a
// multiple of Adam::kRangeAlign so that each half's elementwise steps give the whole's bits.
template <class F>
void by_aligned_halves(bool two, Eigen::Index n, F&& range) {
  const Eigen::Index cut = (n / 2) / nn::Adam::kRangeAlign * nn::Adam::kRangeAlign;
  side_by_side(two, [&] { range(Eigen::Index(0), cut); }, [&] { range(cut, n - cut); });
}

}  // namespace

void Td3::compute_target(const Batch& b, Eigen::Matrix<float, 1, Eigen::Dynamic>& y) {
  compute_target(b, y, Eigen::nbThreads() > 1);
}

void Td3::compute_target(const Batch& b, Eigen::Matrix<float, 1, Eigen::Dynamic>& y, bool twin) {
  const float noise_sigma = static_cast<float>(config_.target_noise);
  const float noise_clip = static_cast<float>(config_.noise_clip);
  const float gamma = static_cast<float>(config_.gamma);
  // 1. Target action: the target actor at s', plus clipped Gaussian noise, clipped to [-1, 1].
  //    The batch is cut into two column blocks (two threads if `twin`), always the same way;
  //    the first block's thread also draws the noise, in column order.
  const Eigen::Index n = b.next_obs.cols();
  next_act_.resize(act_dim_, n);
  target_noise_.resize(act_dim_, n);
  by_halves(twin, n, [&](int p, Eigen::Index begin, Eigen::Index cols) {
    if (p == 0)
      for (Eigen::Index j = 0; j < n; ++j)
        for (Eigen::Index i = 0; i < act_dim_; ++i)
          target_noise_(i, j) = std::clamp(
              noise_sigma * static_cast<float>(noise_rng_.normal()), -noise_clip, noise_clip);
    if (cols == 0) return;
    part_[p].obs = b.next_obs.middleCols(begin, cols);
    next_act_.middleCols(begin, cols) =
        actor_target_.forward(part_[p].obs, nullptr, part_[p].work.actor);
  });
  next_act_ = (next_act_ + target_noise_).unaryExpr([](float a) {
    return std::clamp(a, -1.f, 1.f);
  });

  // 2. Clipped double-Q target: y = r + gamma * not_done * min(Q1'(s', a'), Q2'(s', a')),
  //    or with target_min_weight beta < 1, beta * min + (1 - beta) * max.
  //    The twin target critics run on two threads if `twin`.
  side_by_side(twin, [&] { q1_target_.forward(b.next_obs, &next_act_, target_q1_cache_); },
               [&] { q2_target_.forward(b.next_obs, &next_act_, target_q2_cache_); });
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

namespace {

// Adds the time since the last lap to *slot when profiling (profile != nullptr).
class PhaseClock {
 public:
  explicit PhaseClock(bool on) : on_(on) {
    if (on_) last_ = std::chrono::steady_clock::now();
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

UpdateStats Td3::update(const Batch& b) {
  UpdateStats stats;
  ++iterations_;
  Td3Profile unused;
  Td3Profile& prof = profile_ != nullptr ? *profile_ : unused;
  PhaseClock clock(profile_ != nullptr);
  // With two or more Eigen threads the twin critics run side by side; every product is then
  // single-threaded (Eigen's own GEMM threading busy-waits, which collapses on a shared machine).
  const bool twin = Eigen::nbThreads() > 1;
  const int eigen_threads = Eigen::nbThreads();
  Eigen::setNbThreads(1);
  // 1-2. Smoothed target action a' = clip(actor'(s') + clip(noise)) and
  //      y = r + gamma * not_done * min(Q1'(s', a'), Q2'(s', a')).
  compute_target(b, y_, twin);
  clock.lap(&prof.target);

  // 3. Critic step on MSE(Q1, y) + MSE(Q2, y): each critic's term and Adam step on its own
  //    thread (the terms are independent), the joint gradient-norm clipping in between.
  float mean_q = 0, loss1 = 0, loss2 = 0;
  side_by_side(
      twin, [&] { loss1 = critic_term_backward(q1_, b.obs, b.act, y_, work_.q1, work_.dq1, &mean_q); },
      [&] {
        loss2 = critic_term_backward(q2_, b.obs, b.act, y_, work_.q2, work_.dq2,
                                     static_cast<float*>(nullptr));
      });
  clock.lap(&prof.critic);
  stats.critic_loss = double(loss1) + double(loss2);
  stats.mean_q = mean_q;
  if (config_.max_grad_norm > 0)
    nn::clip_grad_norm(q1_.grads(), q2_.grads(), config_.max_grad_norm);
  //    Every policy_delay iterations the critics' soft updates (step 4's in TD3.py) follow
  //    their Adam steps on the same thread: the actor step does not change the critics.
  const bool delayed = iterations_ % config_.policy_delay == 0;
  side_by_side(
      twin,
      [&] {
        q1_opt_.step(q1_.params(), q1_.grads());
        if (delayed) soft_update(q1_, q1_target_);
      },
      [&] {
        q2_opt_.step(q2_.params(), q2_.grads());
        if (delayed) soft_update(q2_, q2_target_);
      });
  clock.lap(&prof.critic_adam);

  // 4. Every policy_delay iterations: actor step on -mean Q1(s, actor(s)), then the actor's
  //    soft update.
  if (delayed) {
    //    The two column blocks of the batch contribute their parts of the loss and of the
    //    gradient side by side; the parts are summed in a fixed order.
    const Eigen::Index n = b.obs.cols();
    float part_loss[2] = {0.f, 0.f};
    by_halves(twin, n, [&](int p, Eigen::Index begin, Eigen::Index cols) {
      part_[p].grads.setZero(actor_.params().size());
      if (cols == 0) return;
      part_[p].obs = b.obs.middleCols(begin, cols);
      part_loss[p] =
          actor_term_backward<float>(actor_, q1_, part_[p].obs, n, part_[p].work, &part_[p].grads);
    });
    clock.lap(&prof.actor);
    stats.actor_loss = double(part_loss[0]) + double(part_loss[1]);
    //    The gradient's parts summed, Adam's step and the soft update, on the parameters' two
    //    halves side by side (cut where each half's elementwise loops give the whole's bits);
    //    clipping needs the whole gradient's norm first.
    const bool clip = config_.max_grad_norm > 0;
    if (clip) {
      actor_.grads() = part_[0].grads + part_[1].grads;
      nn::clip_grad_norm(actor_.grads(), no_grads_, config_.max_grad_norm);
    }
    actor_opt_.begin_step();
    by_aligned_halves(twin, actor_.params().size(), [&](Eigen::Index begin, Eigen::Index count) {
      if (!clip)
        actor_.grads().segment(begin, count) =
            part_[0].grads.segment(begin, count) + part_[1].grads.segment(begin, count);
      actor_opt_.step_range(actor_.params(), actor_.grads(), begin, count);
      soft_update(actor_, actor_target_, begin, count);
    });
    clock.lap(&prof.actor_adam);
    ++prof.actor_updates;
    stats.actor_updated = true;
  }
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
