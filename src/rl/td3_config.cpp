#include "cdds/rl/td3_config.hpp"

namespace cdds::rl {

Td3Config parse_td3(io::MapReader& r) {
  Td3Config c;
  c.gamma = r.get_in<double>("gamma", c.gamma, 0.0, 1.0);
  c.tau = r.get_in<double>("tau", c.tau, 0.0, 1.0);
  c.policy_delay = r.get_in<int>("policy_delay", c.policy_delay, 1, 1000000);
  c.target_noise = r.get_in<double>("target_noise", c.target_noise, 0.0, 10.0);
  c.noise_clip = r.get_in<double>("noise_clip", c.noise_clip, 0.0, 10.0);
  c.batch_size = r.get_in<int>("batch_size", c.batch_size, 1, 1 << 20);
  c.max_grad_norm = r.get_in<double>("max_grad_norm", c.max_grad_norm, 0.0, 1e12);
  c.target_min_weight = r.get_in<double>("target_min_weight", c.target_min_weight, 0.0, 1.0);
  c.actor_adam.lr = r.get_in<double>("actor_lr", c.actor_adam.lr, 0.0, 1.0);
  c.critic_adam.lr = r.get_in<double>("critic_lr", c.critic_adam.lr, 0.0, 1.0);
  const double b1 = r.get_in<double>("adam_beta1", 0.9, 0.0, 0.999999);
  const double b2 = r.get_in<double>("adam_beta2", 0.999, 0.0, 0.999999999);
  const double eps = r.get_in<double>("adam_eps", 1e-8, 0.0, 1.0);
  for (nn::AdamSpec* a : {&c.actor_adam, &c.critic_adam}) {
    a->beta1 = b1;
    a->beta2 = b2;
    a->eps = eps;
  }
  r.finish();
  return c;
}

}  // namespace cdds::rl
