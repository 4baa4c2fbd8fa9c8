#include "cdds/nn/mlp_spec.hpp"

#include <stdexcept>

namespace cdds::nn {

const char* activation_name(Activation a) {
  switch (a) {
    case Activation::kIdentity: return "identity";
    case Activation::kRelu: return "relu";
    case Activation::kTanh: return "tanh";
  }
  return "?";
}

bool parse_activation(const std::string& name, Activation& out) {
  if (name == "identity") out = Activation::kIdentity;
  else if (name == "relu") out = Activation::kRelu;
  else if (name == "tanh") out = Activation::kTanh;
  else return false;
  return true;
}

const char* products_name(Products p) {
  return p == Products::kOrdered ? "ordered" : "eigen";
}

bool parse_products(const std::string& name, Products& out) {
  if (name == "eigen") out = Products::kEigen;
  else if (name == "ordered") out = Products::kOrdered;
  else return false;
  return true;
}

void MlpSpec::check() const {
  if (sizes.size() < 2) throw std::invalid_argument("MlpSpec: needs at least two sizes");
  for (int s : sizes)
    if (s <= 0) throw std::invalid_argument("MlpSpec: sizes must be positive");
  if (static_cast<int>(activations.size()) != num_layers())
    throw std::invalid_argument("MlpSpec: one activation per Linear layer");
  if (side_dim < 0) throw std::invalid_argument("MlpSpec: side_dim must be >= 0");
  if (side_dim > 0 && (side_layer < 0 || side_layer >= num_layers()))
    throw std::invalid_argument("MlpSpec: side_layer out of range");
}

int64_t MlpSpec::num_params() const {
  int64_t n = 0;
  for (int i = 0; i < num_layers(); ++i) n += int64_t(sizes[i + 1]) * (sizes[i] + 1);
  if (side_dim > 0) n += int64_t(sizes[side_layer + 1]) * side_dim;
  return n;
}

int64_t MlpSpec::forward_macs() const {
  int64_t n = 0;
  for (int i = 0; i < num_layers(); ++i) n += int64_t(sizes[i + 1]) * sizes[i];
  if (side_dim > 0) n += int64_t(sizes[side_layer + 1]) * side_dim;
  return n;
}

std::string MlpSpec::describe() const {
  std::string s;
  for (size_t i = 0; i < sizes.size(); ++i) s += (i ? "-" : "") + std::to_string(sizes[i]);
  s += " (";
  for (size_t i = 0; i < activations.size(); ++i)
    s += std::string(i ? ", " : "") + activation_name(activations[i]);
  s += ")";
  if (side_dim > 0)
    s += ", +" + std::to_string(side_dim) + " inputs at layer " + std::to_string(side_layer);
  return s;
}

}  // namespace cdds::nn
