// Adam (Kingma and Ba 2015) over one flat parameter vector, step for step as PyTorch's
// torch.optim.Adam without weight decay or amsgrad:
//     m = b1 m + (1 - b1) g;   v = b2 v + (1 - b2) g^2;   t += 1
//     p -= lr / (1 - b1^t) * m / (sqrt(v) / sqrt(1 - b2^t) + eps)
// with an optional clipping of the gradient's Euclidean norm before the step (done by the caller
// through clip_grad_norm, so that twin networks can be clipped on their joint norm).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>

#include "cdds/core/state_visitor.hpp"

namespace cdds::nn {

struct AdamSpec {
  double lr = 3e-4;     // learning rate (1/gradient units); default 3e-4 (reference TD3)
  double beta1 = 0.9;   // decay of the first moment; default 0.9
  double beta2 = 0.999; // decay of the second moment; default 0.999
  double eps = 1e-8;    // added to the root of the second moment; default 1e-8
};

class Adam {
 public:
  Adam(const AdamSpec& spec, Eigen::Index num_params);
  // One step: updates `params` in place from `grads` (same size as num_params).
  void step(Eigen::Ref<Eigen::VectorXf> params, const Eigen::Ref<const Eigen::VectorXf>& grads);
  // The same step split into ranges of the parameters, for threads side by side: begin_step()
  // once, then step_range() once on each range of a partition. Ranges that start at multiples of
  // kRangeAlign (and end there, or at the end) give step()'s bits: Eigen's vector loop then covers
  // every element as it does in step().
  static constexpr Eigen::Index kRangeAlign = 16;
  void begin_step() { ++t_; }
  void step_range(Eigen::Ref<Eigen::VectorXf> params, const Eigen::Ref<const Eigen::VectorXf>& grads,
                  Eigen::Index begin, Eigen::Index count);

  const AdamSpec& spec() const { return spec_; }
  int64_t steps() const { return t_; }
  const Eigen::VectorXf& first_moment() const { return m_; }
  const Eigen::VectorXf& second_moment() const { return v_; }
  // Moments and step count, as `prefix`/m, /v, /t.
  void visit(StateVisitor& v, const std::string& prefix);

 private:
  AdamSpec spec_;
  Eigen::VectorXf m_, v_;
  int64_t t_ = 0;
};

// Scales the gradients so that their joint Euclidean norm is at most max_norm (as PyTorch's
// clip_grad_norm_, factor max_norm / (norm + 1e-6)); returns the norm before clipping.
// max_norm <= 0 only computes the norm.
double clip_grad_norm(Eigen::Ref<Eigen::VectorXf> a, Eigen::Ref<Eigen::VectorXf> b,
                      double max_norm);

}  // namespace cdds::nn
