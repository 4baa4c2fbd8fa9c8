// The actor and critic shapes: a named preset, optionally overridden key by key from the
// `networks:` section of a config.
//
//   paper  (Table A1 of the paper): actor obs-800-600-400-400-act, ReLU, tanh output; each twin
//          critic obs-800, then 800->600 plus act->600 summed (two matrices, each initialised
//          with its own fan-in), ReLU, 600-600, ReLU, 600-1.
//   small  actor obs-256-256-act; critics [obs; act]-256-256-1 (the action enters the first layer,
//          as in the reference TD3).
//
//   networks:
//     preset: small            # paper | small (default small)
//     products: eigen          # eigen | ordered (default eigen; nn::Products)
//     actor:  {hidden: [256, 256], activation: relu, init: torch}
//     critic: {hidden: [256, 256], activation: relu, action_layer: 0,
//              action_input: concat, init: torch}
//
// action_layer is the index of the Linear layer the action joins (0 = with the state, k = with
// the output of hidden layer k-1); action_input "separate" initialises the action matrix and the
// bias with the fan-in of the action alone (the paper's PyTorch critic), "concat" as one Linear.
#pragma once

#include "cdds/io/yaml_reader.hpp"
#include "cdds/nn/mlp_spec.hpp"

namespace cdds::rl {

// One critic Q(s, a): an MLP over the state whose side input is the action (output width 1).
using CriticSpec = nn::MlpSpec;

struct NetworksConfig {
  nn::MlpSpec actor;  // obs_dim -> act_dim, tanh output
  CriticSpec critic;  // obs_dim (+ act_dim at critic.side_layer) -> 1, identity output
};

// The preset called `name` ("paper" or "small"); throws std::invalid_argument otherwise.
NetworksConfig network_preset(const std::string& name, int obs_dim, int act_dim);

// Reads the `networks:` mapping (see above) and rejects unknown keys.
NetworksConfig parse_networks(io::MapReader& r, int obs_dim, int act_dim);

}  // namespace cdds::rl
