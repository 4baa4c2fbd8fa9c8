#include "cdds/rl/trainer.hpp"

#include <omp.h>

#include <Eigen/Core>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "cdds/core/error.hpp"

namespace cdds::rl {

Trainer::Trainer(const TrainerConfig& config, std::vector<std::unique_ptr<env::Env>> envs,
                 Td3& td3, ReplayBuffer& buffer, uint64_t seed)
    : config_(config),
      envs_(std::move(envs)),
      td3_(td3),
      buffer_(buffer),
      seed_(seed),
      threads_(config.threads > 0 ? config.threads : omp_get_max_threads()),
      noise_rng_(derive_seed(seed, 0xe8)) {
  if (envs_.empty()) throw InputError("train.envs: at least one environment is needed");
  const int n = static_cast<int>(envs_.size());
  obs_.setZero(envs_[0]->obs_dim(), n);
  act_.setZero(envs_[0]->act_dim(), n);
  results_.resize(n);
  recent_.assign(n, std::vector<int64_t>(std::max(config_.delayed_n, 1), -1));
  recent_count_.assign(n, 0);
  Eigen::setNbThreads(threads_);
}

bool Trainer::finished() const {
  return (config_.total_steps > 0 && env_steps_ >= config_.total_steps) ||
         (config_.total_episodes > 0 && episodes_ >= config_.total_episodes);
}

void Trainer::run_updates(int64_t count, Accum& acc) {
  const int batch = td3_.config().batch_size;
  if (count <= 0 || buffer_.size() < std::max<int64_t>(config_.warmup, batch)) return;
  const auto t0 = std::chrono::steady_clock::now();
  for (int64_t u = 0; u < count; ++u) {
    const UpdateStats s = td3_.update(buffer_);  // a batch of `batch` sampled
    acc.critic += s.critic_loss;
    acc.q += s.mean_q;
    ++acc.n;
    if (s.actor_updated) {
      acc.actor += s.actor_loss;
      ++acc.n_actor;
    }
  }
  updates_ += count;
  acc.seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void Trainer::apply_delayed_reward(int i, float terminal_reward) {
  // recent_[i] is a ring of the episode's last n buffer indices; the newest (k = 1) sits in slot
  // (count - 1) mod n, the one k steps back in (count - k) mod n.
  const int n = config_.delayed_n;
  const int have = std::min(recent_count_[i], n);
  for (int k = 1; k <= have; ++k) {
    const int slot = (recent_count_[i] - k) % n;
    const double w = delayed_reward_weight(config_.delayed_shape, n, k);
    buffer_.add_reward(recent_[i][slot], static_cast<float>(w * terminal_reward));
  }
}

std::vector<EpisodeStats> Trainer::run_round() {
  const int n = static_cast<int>(envs_.size());
  std::vector<EpisodeStats> stats(n);
  std::vector<char> active(n, 1);
  std::vector<std::vector<double>> extras(n);
  for (int i = 0; i < n; ++i) {
    stats[i].episode = episodes_ + i;
    obs_.col(i) = envs_[i]->reset(derive_seed(seed_, static_cast<uint64_t>(episodes_ + i)));
    extras[i].assign(envs_[i]->extra_names().size(), 0.0);
    recent_count_[i] = 0;
  }
  Accum acc;
  int n_active = n;
  while (n_active > 0) {
    // Actions for every environment as one batch, then noise in env order.
    if (env_steps_ < config_.start_steps) {
      for (int i = 0; i < n; ++i)
        for (Eigen::Index d = 0; d < act_.rows(); ++d)
          act_(d, i) = active[i] ? static_cast<float>(noise_rng_.uniform(-1.0, 1.0)) : 0.f;
    } else {
      td3_.act_batch(obs_, act_);
      const double sigma = exploration_sigma(config_, env_steps_);
      for (int i = 0; i < n; ++i) {
        if (!active[i]) continue;
        for (Eigen::Index d = 0; d < act_.rows(); ++d)
          act_(d, i) = std::clamp(act_(d, i) + static_cast<float>(sigma * noise_rng_.normal()),
                                  -1.f, 1.f);
      }
    }
    // Step the active environments in parallel.
#pragma omp parallel for num_threads(threads_) schedule(static) if (n_active > 1)
    for (int i = 0; i < n; ++i)
      if (active[i]) results_[i] = envs_[i]->step(act_.col(i));
    // Store the transitions in env order.
    int stepped = 0;
    for (int i = 0; i < n; ++i) {
      if (!active[i]) continue;
      const env::StepResult& r = results_[i];
      const int64_t idx =
          buffer_.add(obs_.col(i), act_.col(i), r.reward, r.obs, r.terminated, r.truncated);
      if (r.terminated && config_.delayed_n > 0) apply_delayed_reward(i, r.reward);
      if (config_.delayed_n > 0) recent_[i][recent_count_[i]++ % config_.delayed_n] = idx;
      stats[i].ret += r.reward;
      ++stats[i].length;
      for (size_t e = 0; e < extras[i].size(); ++e) extras[i][e] += r.extras[e];
      obs_.col(i) = r.obs;
      ++stepped;
      if (r.terminated || r.truncated) {
        stats[i].terminated = r.terminated;
        active[i] = 0;
        --n_active;
      }
    }
    env_steps_ += stepped;
    if (config_.schedule == Schedule::kPerStep) run_updates(stepped, acc);
  }
  if (config_.schedule == Schedule::kPerEpisode) {
    int64_t steps = 0;
    for (const auto& s : stats) steps += s.length;
    run_updates(steps, acc);
  }
  episodes_ += n;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (int i = 0; i < n; ++i) {
    EpisodeStats& s = stats[i];
    s.env_steps = env_steps_;
    s.extras_mean.resize(extras[i].size());
    for (size_t e = 0; e < extras[i].size(); ++e)
      s.extras_mean[e] = s.length > 0 ? extras[i][e] / s.length : 0.0;
    s.critic_loss = acc.n > 0 ? acc.critic / acc.n : nan;
    s.actor_loss = acc.n_actor > 0 ? acc.actor / acc.n_actor : nan;
    s.mean_q = acc.n > 0 ? acc.q / acc.n : nan;
    s.sigma = sigma();
    s.updates_per_s = acc.seconds > 0 ? acc.n / acc.seconds : 0.0;
  }
  return stats;
}

void Trainer::visit(StateVisitor& v) {
  int64_t counters[3] = {episodes_, env_steps_, updates_};
  v.int64s("trainer/counters", counters, 3);
  Rng::State s = noise_rng_.state();
  v.uint64s("trainer/noise_rng", s.data(), s.size());
  if (v.reading()) {
    episodes_ = counters[0];
    env_steps_ = counters[1];
    updates_ = counters[2];
    noise_rng_.set_state(s);
  }
}

EvalResult evaluate(env::Env& env, const Td3& td3, int episodes, uint64_t seed) {
  EvalResult out;
  const size_t n_extras = env.extra_names().size();
  out.extras_mean.assign(n_extras, 0.0);
  int64_t total_steps = 0;
  for (int e = 0; e < episodes; ++e) {
    Eigen::VectorXf obs = env.reset(derive_seed(seed, static_cast<uint64_t>(e)));
    double ret = 0;
    int len = 0;
    for (;;) {
      const env::StepResult r = env.step(td3.act(obs));
      ret += r.reward;
      ++len;
      for (size_t i = 0; i < n_extras; ++i) out.extras_mean[i] += r.extras[i];
      obs = r.obs;
      if (r.terminated || r.truncated) {
        out.terminated += r.terminated ? 1 : 0;
        break;
      }
    }
    total_steps += len;
    out.returns.push_back(ret);
    out.lengths.push_back(len);
    out.mean_return += ret / episodes;
  }
  for (double& x : out.extras_mean) x /= std::max<int64_t>(1, total_steps);
  return out;
}

}  // namespace cdds::rl
