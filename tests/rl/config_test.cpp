// The td3:, networks: and train: parsers: defaults, presets, overrides and one-line errors.
#include <gtest/gtest.h>

#include "cdds/rl/networks_config.hpp"
#include "cdds/rl/td3_config.hpp"
#include "cdds/rl/trainer_config.hpp"

using cdds::InputError;
using cdds::io::MapReader;
using cdds::io::YamlDoc;
using namespace cdds::rl;

namespace {
std::string error_of(const std::string& yaml, const std::string& section) {
  auto doc = YamlDoc::from_string(yaml, "c.yaml");
  MapReader root(doc, doc.root(), "");
  MapReader r = root.map(section);
  try {
    if (section == "td3") parse_td3(r);
    else if (section == "train") parse_trainer(r);
    else parse_networks(r, 25, 2);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}
}  // namespace

TEST(Td3Config, DefaultsAreTheReferenceOnes) {
  auto doc = YamlDoc::from_string("td3: {}\n", "c.yaml");
  MapReader root(doc, doc.root(), "");
  MapReader r = root.map("td3");
  const Td3Config c = parse_td3(r);
  EXPECT_EQ(c.policy_delay, 2);
  EXPECT_DOUBLE_EQ(c.target_noise, 0.2);
  EXPECT_DOUBLE_EQ(c.noise_clip, 0.5);
  EXPECT_DOUBLE_EQ(c.target_min_weight, 1.0);
  EXPECT_DOUBLE_EQ(c.tau, 0.005);
  EXPECT_DOUBLE_EQ(c.gamma, 0.99);
  EXPECT_DOUBLE_EQ(c.actor_adam.lr, 3e-4);
}

TEST(Td3Config, ReadsValuesAndNamesBadOnes) {
  auto doc = YamlDoc::from_string("td3:\n  gamma: 0.98\n  actor_lr: 0.001\n  critic_lr: 0.002\n",
                                  "c.yaml");
  MapReader root(doc, doc.root(), "");
  MapReader r = root.map("td3");
  const Td3Config c = parse_td3(r);
  EXPECT_DOUBLE_EQ(c.gamma, 0.98);
  EXPECT_DOUBLE_EQ(c.actor_adam.lr, 0.001);
  EXPECT_DOUBLE_EQ(c.critic_adam.lr, 0.002);
  EXPECT_EQ(error_of("td3:\n  tau: 2\n", "td3"), "c.yaml:2: td3.tau: must be in [0, 1], got 2");
  EXPECT_EQ(error_of("td3:\n  target_min_weight: 1.5\n", "td3"),
            "c.yaml:2: td3.target_min_weight: must be in [0, 1], got 1.5");
  EXPECT_EQ(error_of("td3:\n  policy_dealy: 2\n", "td3"),
            "c.yaml:2: td3.policy_dealy: unknown key (did you mean \"td3.policy_delay\"?)");
}

TEST(NetworksConfig, PaperPresetIsTableA1) {
  auto doc = YamlDoc::from_string("networks: {preset: paper}\n", "c.yaml");
  MapReader root(doc, doc.root(), "");
  MapReader r = root.map("networks");
  const NetworksConfig n = parse_networks(r, 25, 2);
  EXPECT_EQ(n.actor.sizes, (std::vector<int>{25, 800, 600, 400, 400, 2}));
  EXPECT_EQ(n.actor.activations.back(), cdds::nn::Activation::kTanh);
  EXPECT_EQ(n.critic.sizes, (std::vector<int>{25, 800, 600, 600, 1}));
  EXPECT_EQ(n.critic.side_dim, 2);
  EXPECT_EQ(n.critic.side_layer, 1);
  EXPECT_TRUE(n.critic.side_separate);
  EXPECT_EQ(n.critic.activations.back(), cdds::nn::Activation::kIdentity);
}

TEST(NetworksConfig, OverridesOnTopOfAPreset) {
  auto doc = YamlDoc::from_string(
      "networks:\n  preset: small\n  actor: {hidden: [400, 300]}\n  critic: {hidden: [64]}\n",
      "c.yaml");
  MapReader root(doc, doc.root(), "");
  MapReader r = root.map("networks");
  const NetworksConfig n = parse_networks(r, 3, 1);
  EXPECT_EQ(n.actor.sizes, (std::vector<int>{3, 400, 300, 1}));
  EXPECT_EQ(n.critic.sizes, (std::vector<int>{3, 64, 1}));
  EXPECT_EQ(n.critic.side_layer, 0);
  EXPECT_EQ(error_of("networks:\n  preset: huge\n", "networks"),
            "c.yaml:2: networks.preset: must be one of paper, small, got \"huge\"");
  EXPECT_EQ(error_of("networks:\n  critic: {hidden: [64], action_layer: 3}\n", "networks"),
            "c.yaml:2: networks.critic.action_layer: must be in [0, 1], got 3");
}

TEST(TrainerConfig, ReadsTheSection) {
  auto doc = YamlDoc::from_string(
      "train:\n  schedule: per_episode\n  start_steps: 100\n"
      "  exploration: {sigma_start: 1.0, sigma_end: 0.1, decay_steps: 500000}\n"
      "  delayed_reward: {n: 10, shape: exponential}\n  envs: 4\n",
      "c.yaml");
  MapReader root(doc, doc.root(), "");
  MapReader r = root.map("train");
  const TrainerConfig c = parse_trainer(r);
  EXPECT_EQ(c.schedule, Schedule::kPerEpisode);
  EXPECT_EQ(c.start_steps, 100);
  EXPECT_EQ(c.warmup, 100);  // defaults to start_steps
  EXPECT_DOUBLE_EQ(c.sigma_start, 1.0);
  EXPECT_EQ(c.sigma_decay_steps, 500000);
  EXPECT_EQ(c.delayed_n, 10);
  EXPECT_EQ(c.delayed_shape, DelayedShape::kExponential);
  EXPECT_EQ(c.envs, 4);
  EXPECT_EQ(error_of("train:\n  schedule: sometimes\n", "train"),
            "c.yaml:2: train.schedule: must be one of per_step, per_episode, got \"sometimes\"");
}
