#include "cdds/deploy/policy.hpp"

#include <cmath>
#include <utility>

#include "cdds/deploy/observation.hpp"

namespace cdds::deploy {

void Policy::activate(Activation a, Eigen::VectorXf& h) {
  switch (a) {
    case Activation::kRelu: h = h.cwiseMax(0.0f); break;
    case Activation::kTanh: h = h.array().tanh(); break;
    case Activation::kSigmoid: h = (1.0f + (-h.array()).exp()).inverse(); break;
    case Activation::kLinear: break;
  }
}

Policy::Policy(ActorModel model) : model_(std::move(model)) {
  validate_actor(model_, "actor");
  for (const std::string& a : model_.activations) {
    activations_.push_back(a == "relu"      ? Activation::kRelu
                           : a == "tanh"    ? Activation::kTanh
                           : a == "sigmoid" ? Activation::kSigmoid
                                            : Activation::kLinear);
  }
  obs_ = Eigen::VectorXf::Zero(deploy::obs_dim(model_.meta));
  history_ = BinHistory(model_.meta.lidar_bins, model_.meta.obs_history);
  for (const Eigen::VectorXf& b : model_.b) hidden_.push_back(Eigen::VectorXf::Zero(b.size()));
  bins_.assign(static_cast<size_t>(model_.meta.lidar_bins), 0.0f);
  const PolicyMeta& m = model_.meta;
  guard_ = FootprintGuard(m.guard, m.chair,
                          {m.lidar_beams, m.lidar_fov, m.lidar_range_max, m.lidar_range_min,
                           m.control_period, m.v_max, m.omega_max});
}

Policy Policy::load(const std::string& path, const LoadOptions& options) {
  return Policy(load_actor(path, options));
}

const Eigen::VectorXf& Policy::forward() {
  const Eigen::VectorXf* x = &obs_;
  for (size_t i = 0; i < model_.W.size(); ++i) {
    Eigen::VectorXf& h = hidden_[i];
    h.noalias() = model_.W[i] * *x;
    h += model_.b[i];
    activate(activations_[i], h);
    x = &h;
  }
  return *x;
}

Eigen::VectorXf Policy::actor_output(const Eigen::VectorXf& obs) const {
  if (obs.size() != obs_.size()) {
    throw InputError("actor_output: expected an observation of " + std::to_string(obs_.size()) +
                     " entries, got " + std::to_string(obs.size()));
  }
  Eigen::VectorXf x = obs;
  for (size_t i = 0; i < model_.W.size(); ++i) {
    Eigen::VectorXf h = model_.W[i] * x + model_.b[i];
    activate(activations_[i], h);
    x = std::move(h);
  }
  return x;
}

Command Policy::finish(const float* bins, double v_user, double omega_user, double v_chair,
                       double omega_chair) {
  const PolicyMeta& m = model_.meta;
  fill_observation(bins, m.lidar_bins, static_cast<float>(m.lidar_range_min),
                   static_cast<float>(m.lidar_range_max), v_user, omega_user, v_chair, omega_chair,
                   m.v_max, m.omega_max, obs_.data());
  history_.push(obs_.data());
  history_.write(obs_.data() + m.lidar_bins + kSpeedInputs);
  const Eigen::VectorXf& a = forward();
  Command c;
  map_action(m.action_mode, a[0], a[1], v_user, omega_user, m.v_max, m.omega_max, &c.v_ref,
             &c.omega_ref);
  const double r = nearest_range(bins, m.lidar_bins, static_cast<float>(m.lidar_range_min),
                                 static_cast<float>(m.lidar_range_max));
  const double alpha = filter_coefficient(m.output_filter_alpha, r, m.output_filter_fade_range);
  if (alpha > 0 && has_previous_) {
    c.v_ref = alpha * previous_.v_ref + (1 - alpha) * c.v_ref;
    c.omega_ref = alpha * previous_.omega_ref + (1 - alpha) * c.omega_ref;
  }
  previous_ = c;
  has_previous_ = true;
  const double w = actor_authority(r, m.arbitration_full_range, m.arbitration_free_range);
  if (w < 1) {
    c.v_ref = w * c.v_ref + (1 - w) * v_user;
    c.omega_ref = w * c.omega_ref + (1 - w) * omega_user;
  }
  return c;
}

namespace {
// Whether the four speeds are something to act on (policy.hpp: finite, within kMaxInputSpeed).
bool usable_speeds(double v_user, double omega_user, double v_chair, double omega_chair) {
  for (const double v : {v_user, omega_user, v_chair, omega_chair}) {
    if (!(std::abs(v) <= kMaxInputSpeed)) return false;  // NaN fails too
  }
  return true;
}
}  // namespace

Command Policy::act_bins(const float* bins, double v_user, double omega_user, double v_chair,
                         double omega_chair) {
  if (guard_.enabled()) {
    throw InputError("act_bins: this policy has a footprint guard (meta/guard_horizon > 0), "
                     "which needs the raw scan: use act_scan");
  }
  if (!usable_speeds(v_user, omega_user, v_chair, omega_chair)) return Command{};
  return finish(bins, v_user, omega_user, v_chair, omega_chair);
}

Command Policy::act_scan(const float* ranges, int n, double v_user, double omega_user,
                         double v_chair, double omega_chair) {
  const PolicyMeta& m = model_.meta;
  if (n != m.lidar_beams) {
    throw InputError("act_scan: the policy expects a scan of " + std::to_string(m.lidar_beams) +
                     " beams, got " + std::to_string(n));
  }
  if (!usable_speeds(v_user, omega_user, v_chair, omega_chair)) {
    guarded_ = false;
    return Command{};
  }
  bin_scan(ranges, n, m.lidar_bins, static_cast<float>(m.lidar_range_min),
           static_cast<float>(m.lidar_range_max), bins_.data());
  Command c = finish(bins_.data(), v_user, omega_user, v_chair, omega_chair);
  guard_.observe(ranges, v_chair, omega_chair);
  guarded_ = guard_.apply(&c.v_ref, &c.omega_ref, v_user, omega_user);
  return c;
}

}  // namespace cdds::deploy
