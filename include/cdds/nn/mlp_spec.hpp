// The shape of a multi-layer perceptron: layer widths, the activation after each Linear layer,
// an optional second input joining at one layer (the critic's action), and the initialisation.
// A spec is built once (from YAML presets in rl/networks_config.hpp) and never mutated; the
// weights live in nn::MlpT.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace cdds::nn {

enum class Activation { kIdentity, kRelu, kTanh };

// "identity", "relu", "tanh" (the names used in YAML and in exported policies).
const char* activation_name(Activation a);
// The activation called `name`; false if there is none.
bool parse_activation(const std::string& name, Activation& out);

enum class Init {
  kTorchDefault,   // PyTorch's nn.Linear default: W and b uniform in +-1/sqrt(fan_in)
  kXavierUniform,  // W uniform in +-sqrt(6/(fan_in+fan_out)), b = 0
};

// How the layers' matrix products are summed (nn/ordered_gemm.hpp). Both give the same
// network up to rounding; trained weights differ between them.
enum class Products {
  kEigen,    // Eigen's blocked products: the sums' order, and so the bits, follow the build's
             // instruction set (the default: it reproduces every run made before kOrdered)
  kOrdered,  // each output summed in one order: the same bits on AVX2, AVX-512 and without
             // either; AVX-512 is used where the CPU has it (about twice Eigen's AVX2 speed)
};

// "eigen", "ordered" (the names used in YAML).
const char* products_name(Products p);
// The products called `name`; false if there are none.
bool parse_products(const std::string& name, Products& out);

struct MlpSpec {
  // Widths, input first and output last: {25, 800, 600, 400, 400, 2}. At least two entries;
  // no default.
  std::vector<int> sizes;
  // Activation after each Linear layer (sizes.size() - 1 entries). No default.
  std::vector<Activation> activations;
  // Width of a second input that enters Linear layer `side_layer` through its own weight matrix
  // Ws, summed with W * h before the bias: z = W h + Ws a + b (the critic's action). 0 = none.
  int side_dim = 0;
  // Index of the Linear layer the side input joins (0 = the first; then the layer equals one
  // Linear over the concatenation [x; a], as in the reference TD3 critic). Default 0.
  int side_layer = 0;
  // Initialisation of the side layer. false (default): as one Linear over [h; a], so both W and Ws
  // use fan_in = in + side_dim. true: as the paper's critic, two Linear layers with their own
  // fan_in (in for W, side_dim for Ws and the bias).
  bool side_separate = false;
  // Weight initialisation. Default kTorchDefault.
  Init init = Init::kTorchDefault;
  // How the products are summed (float networks; double ones always use Eigen's). Default kEigen.
  Products products = Products::kEigen;

  int num_layers() const { return static_cast<int>(sizes.size()) - 1; }
  int input_dim() const { return sizes.front(); }
  int output_dim() const { return sizes.back(); }
  // Throws std::invalid_argument naming the problem if the spec is inconsistent (a bug of the
  // caller: YAML parsers validate their values before building a spec).
  void check() const;
  // Number of parameters (weights and biases).
  int64_t num_params() const;
  // Multiply-adds of one forward pass for one sample.
  int64_t forward_macs() const;
  // "25-800-600-400-400-2 (relu, relu, relu, relu, tanh)" plus the side input if any.
  std::string describe() const;
};

}  // namespace cdds::nn
