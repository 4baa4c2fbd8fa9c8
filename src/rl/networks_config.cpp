#include "cdds/rl/networks_config.hpp"

#include <stdexcept>

namespace cdds::rl {

namespace {

nn::MlpSpec actor_spec(int obs_dim, int act_dim, const std::vector<int>& hidden,
                       nn::Activation act, nn::Init init) {
  nn::MlpSpec s;
  s.sizes.push_back(obs_dim);
  for (int h : hidden) s.sizes.push_back(h);
  s.sizes.push_back(act_dim);
  s.activations.assign(hidden.size(), act);
  s.activations.push_back(nn::Activation::kTanh);
  s.init = init;
  return s;
}

CriticSpec critic_spec(int obs_dim, int act_dim, const std::vector<int>& hidden, nn::Activation act,
                       int action_layer, bool separate, nn::Init init) {
  CriticSpec s;
  s.sizes.push_back(obs_dim);
  for (int h : hidden) s.sizes.push_back(h);
  s.sizes.push_back(1);
  s.activations.assign(hidden.size(), act);
  s.activations.push_back(nn::Activation::kIdentity);
  s.side_dim = act_dim;
  s.side_layer = action_layer;
  s.side_separate = separate;
  s.init = init;
  return s;
}

std::vector<int> hidden_of(const nn::MlpSpec& s) {
  return std::vector<int>(s.sizes.begin() + 1, s.sizes.end() - 1);
}

nn::Init read_init(io::MapReader& r, nn::Init def) {
  const std::string v = r.get_choice("init", def == nn::Init::kTorchDefault ? "torch" : "xavier",
                                     {"torch", "xavier"});
  return v == "torch" ? nn::Init::kTorchDefault : nn::Init::kXavierUniform;
}

nn::Activation read_activation(io::MapReader& r, nn::Activation def) {
  const std::string v = r.get_choice("activation", nn::activation_name(def), {"relu", "tanh"});
  nn::Activation a = def;
  nn::parse_activation(v, a);
  return a;
}

std::vector<int> read_hidden(io::MapReader& r, const std::vector<int>& def) {
  const std::vector<int> h = r.get<std::vector<int>>("hidden", def);
  if (h.empty()) r.fail("hidden", "needs at least one hidden layer");
  for (int w : h)
    if (w <= 0 || w > 65536) r.fail("hidden", "widths must be in [1, 65536], got " + std::to_string(w));
  return h;
}

}  // namespace

NetworksConfig network_preset(const std::string& name, int obs_dim, int act_dim) {
  const auto relu = nn::Activation::kRelu;
  const auto torch = nn::Init::kTorchDefault;
  NetworksConfig c;
  if (name == "paper") {
    c.actor = actor_spec(obs_dim, act_dim, {800, 600, 400, 400}, relu, torch);
    c.critic = critic_spec(obs_dim, act_dim, {800, 600, 600}, relu, 1, true, torch);
  } else if (name == "small") {
    c.actor = actor_spec(obs_dim, act_dim, {256, 256}, relu, torch);
    c.critic = critic_spec(obs_dim, act_dim, {256, 256}, relu, 0, false, torch);
  } else {
    throw std::invalid_argument("unknown network preset \"" + name + "\" (paper, small)");
  }
  return c;
}

NetworksConfig parse_networks(io::MapReader& r, int obs_dim, int act_dim) {
  const std::string preset = r.get_choice("preset", "small", {"paper", "small"});
  NetworksConfig c = network_preset(preset, obs_dim, act_dim);

  io::MapReader a = r.map("actor");
  const std::vector<int> ah = read_hidden(a, hidden_of(c.actor));
  const nn::Activation aact = read_activation(a, c.actor.activations.front());
  const nn::Init ainit = read_init(a, c.actor.init);
  a.finish();
  c.actor = actor_spec(obs_dim, act_dim, ah, aact, ainit);

  io::MapReader q = r.map("critic");
  const std::vector<int> qh = read_hidden(q, hidden_of(c.critic));
  const nn::Activation qact = read_activation(q, c.critic.activations.front());
  const int layer = q.get_in<int>("action_layer", std::min<int>(c.critic.side_layer, qh.size()), 0,
                                  static_cast<int>(qh.size()));
  const bool separate =
      q.get_choice("action_input", c.critic.side_separate ? "separate" : "concat",
                   {"separate", "concat"}) == "separate";
  const nn::Init qinit = read_init(q, c.critic.init);
  q.finish();
  c.critic = critic_spec(obs_dim, act_dim, qh, qact, layer, separate, qinit);
  nn::Products products = nn::Products::kEigen;
  nn::parse_products(r.get_choice("products", "eigen", {"eigen", "ordered"}), products);
  c.actor.products = c.critic.products = products;
  r.finish();
  return c;
}

}  // namespace cdds::rl
