#include "cdds/nn/adam.hpp"

#include <cmath>

namespace cdds::nn {

Adam::Adam(const AdamSpec& spec, Eigen::Index num_params) : spec_(spec) {
  m_.setZero(num_params);
  v_.setZero(num_params);
}

namespace {

// The step's formula on whole vectors or on ranges of them (Eigen segments).
template <class P, class G, class M>
void adam_formula(const AdamSpec& spec, int64_t t, P&& params, const G& grads, M&& m, M&& v) {
  const float b1 = static_cast<float>(spec.beta1), b2 = static_cast<float>(spec.beta2);
  const double bias1 = 1.0 - std::pow(spec.beta1, double(t));
  const double bias2 = 1.0 - std::pow(spec.beta2, double(t));
  const float step_size = static_cast<float>(spec.lr / bias1);
  const float inv_sqrt_bias2 = static_cast<float>(1.0 / std::sqrt(bias2));
  const float eps = static_cast<float>(spec.eps);
  m = b1 * m + (1.f - b1) * grads;
  v = b2 * v + (1.f - b2) * grads.cwiseProduct(grads);
  params.array() -= step_size * m.array() / (v.array().sqrt() * inv_sqrt_bias2 + eps);
}

}  // namespace

void Adam::step(Eigen::Ref<Eigen::VectorXf> params, const Eigen::Ref<const Eigen::VectorXf>& grads) {
  begin_step();
  adam_formula(spec_, t_, params, grads, m_, v_);
}

void Adam::step_range(Eigen::Ref<Eigen::VectorXf> params,
                      const Eigen::Ref<const Eigen::VectorXf>& grads, Eigen::Index begin,
                      Eigen::Index count) {
  adam_formula(spec_, t_, params.segment(begin, count), grads.segment(begin, count),
               m_.segment(begin, count), v_.segment(begin, count));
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
