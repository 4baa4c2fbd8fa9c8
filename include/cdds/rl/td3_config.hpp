// The hyper-parameters of TD3 alone (Fujimoto et al. 2018), with the reference implementation's
// defaults (TD3.py). Read from the `td3:` section of a config.
#pragma once

#include "cdds/io/yaml_reader.hpp"
#include "cdds/nn/adam.hpp"

namespace cdds::rl {

struct Td3Config {
  double gamma = 0.99;        // discount factor per step; default 0.99
  double tau = 0.005;         // Polyak factor of the soft target updates; default 0.005
  int policy_delay = 2;       // critic updates per actor (and target) update; default 2
  double target_noise = 0.2;  // std-dev of the target policy smoothing noise (action units); 0.2
  double noise_clip = 0.5;    // the smoothing noise is clipped to +-noise_clip; default 0.5
  int batch_size = 256;       // transitions per update; default 256
  nn::AdamSpec actor_adam;    // actor optimiser (lr default 3e-4, betas 0.9/0.999, eps 1e-8)
  nn::AdamSpec critic_adam;   // optimiser of each critic (same defaults)
  double max_grad_norm = 0;   // clip each step's gradient norm (twin critics jointly); 0 = off
  // Weight beta of min(Q1', Q2') in the target, against their max: y = r + gamma * not_done *
  // (beta * min + (1 - beta) * max), in [0, 1]; default 1 = TD3's clipped double Q. Below 1
  // the target is less pessimistic (weighted double Q, as in WD3, He and Hou 2020).
  double target_min_weight = 1.0;
};

// Reads the `td3:` mapping:
//   gamma, tau, policy_delay, target_noise, noise_clip, batch_size, max_grad_norm,
//   target_min_weight, actor_lr, critic_lr, adam_beta1, adam_beta2, adam_eps
// and rejects unknown keys.
Td3Config parse_td3(io::MapReader& r);

}  // namespace cdds::rl
