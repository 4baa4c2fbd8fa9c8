#include "cdds/nn/adam.hpp"

#include <cmath>

namespace cdds::nn {

Adam::Adam(const AdamSpec& spec, Eigen::Index num_params) : spec_(spec) {
  m_.setZero(num_params);
  v_.setZero(num_params);
}

void Adam::step(Eigen::Ref<Eigen::VectorXf> params, const Eigen::Ref<const Eigen::VectorXf>& grads) {
  ++t_;
  const float b1 = static_cast<float>(spec_.beta1), b2 = static_cast<float>(spec_.beta2);
  const double bias1 = 1.0 - std::pow(spec_.beta1, double(t_));
  const double bias2 = 1.0 - std::pow(spec_.beta2, double(t_));
  const float step_size = static_cast<float>(spec_.lr / bias1);
  const float inv_sqrt_bias2 = static_cast<float>(1.0 / std::sqrt(bias2));
  const float eps = static_cast<float>(spec_.eps);
  m_ = b1 * m_ + (1.f - b1) * grads;
  v_ = b2 * v_ + (1.f - b2) * grads.cwiseProduct(grads);
  params.array() -= step_size * m_.array() / (v_.array().sqrt() * inv_sqrt_bias2 + eps);
}

void Adam::visit(StateVisitor& v, const std::string& prefix) {
  v.floats(prefix + "/m", m_.data(), static_cast<size_t>(m_.size()));
  v.floats(prefix + "/v", v_.data(), static_cast<size_t>(v_.size()));
  v.int64s(prefix + "/t", &t_, 1);
}

double clip_grad_norm(Eigen::Ref<Eigen::VectorXf> a, Eigen::Ref<Eigen::VectorXf> b,
                      double max_norm) {
  const double sq = double(a.squaredNorm()) + double(b.squaredNorm());
  const double norm = std::sqrt(sq);
  const double coef = max_norm / (norm + 1e-6);
  if (max_norm > 0 && coef < 1.0) {
    const float scale = static_cast<float>(coef);
    a *= scale;
    b *= scale;
  }
  return norm;
}

}  // namespace cdds::nn
