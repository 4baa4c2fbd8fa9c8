#include "cdds/nn/mlp.hpp"

#include <cmath>
#include <type_traits>

#include "cdds/nn/ordered_gemm.hpp"

namespace cdds::nn {

namespace {

// The layers' products in the fixed order of nn::ordered_gemm (float networks with
// Products::kOrdered); the callers use Eigen's otherwise.
template <class S>
constexpr bool kCanOrder = std::is_same_v<S, float>;

// C (m x x.cols()) = or += A (m x x.rows()) x, then + bias and max(0, .) if `bias` is given
// (the layer's last product, its activation relu when `relu`).
template <class S, class M>
void ordered_times(const S* a, int m, const M& x, S* c, bool accumulate,
                   const S* bias = nullptr, bool relu = false) {
  if constexpr (kCanOrder<S>)
    ordered_gemm_bias(m, int(x.cols()), int(x.rows()), a, m, x.data(), 1, x.rows(), c, m,
                      accumulate, bias, relu);
}

// C (d.rows() x x.rows()) = d x^T: a weight gradient, summed over the batch.
template <class S, class M>
void ordered_times_transposed(const M& d, const M& x, S* c) {
  if constexpr (kCanOrder<S>)
    ordered_gemm(int(d.rows()), int(x.rows()), int(d.cols()), d.data(), int(d.rows()), x.data(),
                 x.rows(), 1, c, int(d.rows()), false);
}

// out (cols x d.cols()) = A^T d, A (rows x cols): a gradient through a layer.
template <class S, class M>
void ordered_transposed_times(const S* a, int rows, int cols, const M& d, M& out) {
  if constexpr (kCanOrder<S>)
    ordered_gemm_at(cols, int(d.cols()), rows, a, rows, d.data(), 1, d.rows(), out.data(), cols,
                    false);
}

}  // namespace

template <class S>
MlpT<S>::MlpT(const MlpSpec& spec) : spec_(spec) {
  spec_.check();
  int64_t n = 0;
  for (int i = 0; i < spec_.num_layers(); ++i) {
    Offsets o;
    o.w = n;
    n += int64_t(spec_.sizes[i + 1]) * spec_.sizes[i];
    if (spec_.side_dim > 0 && i == spec_.side_layer) {
      side_off_ = n;
      n += int64_t(spec_.sizes[i + 1]) * spec_.side_dim;
    }
    o.b = n;
    n += spec_.sizes[i + 1];
    off_.push_back(o);
  }
  params_.setZero(n);
  grads_.setZero(n);
}

template <class S>
void MlpT<S>::init(Rng& rng) {
  auto fill = [&](S* p, int64_t count, double bound) {
    for (int64_t k = 0; k < count; ++k) p[k] = static_cast<S>(rng.uniform(-bound, bound));
  };
  for (int i = 0; i < num_layers(); ++i) {
    const int in = spec_.sizes[i], out = spec_.sizes[i + 1];
    const bool side = spec_.side_dim > 0 && i == spec_.side_layer;
    const int joint_in = in + (side && !spec_.side_separate ? spec_.side_dim : 0);
    const int bias_fan_in = side && spec_.side_separate ? spec_.side_dim : joint_in;
    if (spec_.init == Init::kTorchDefault) {
      fill(params_.data() + off_[i].w, int64_t(out) * in, 1.0 / std::sqrt(double(joint_in)));
      if (side) {
        const int fan = spec_.side_separate ? spec_.side_dim : joint_in;
        fill(params_.data() + side_off_, int64_t(out) * spec_.side_dim,
             1.0 / std::sqrt(double(fan)));
      }
      fill(params_.data() + off_[i].b, out, 1.0 / std::sqrt(double(bias_fan_in)));
    } else {
      fill(params_.data() + off_[i].w, int64_t(out) * in, std::sqrt(6.0 / (joint_in + out)));
      if (side) {
        const int fan = spec_.side_separate ? spec_.side_dim : joint_in;
        fill(params_.data() + side_off_, int64_t(out) * spec_.side_dim,
             std::sqrt(6.0 / (fan + out)));
      }
      bias(i).setZero();
    }
  }
}

template <class S>
const typename MlpT<S>::Matrix& MlpT<S>::forward(const Matrix& x, const Matrix* side,
                                                MlpCacheT<S>& cache) const {
  const int n_layers = num_layers();
  const bool ordered = kCanOrder<S> && spec_.products == Products::kOrdered;
  cache.h.resize(n_layers);
  const Eigen::Index batch = x.cols();
  for (int i = 0; i < n_layers; ++i) {
    const Matrix& in = i == 0 ? x : cache.h[i - 1];
    Matrix& h = cache.h[i];
    h.resize(spec_.sizes[i + 1], batch);
    const bool side_here = side != nullptr && spec_.side_dim > 0 && i == spec_.side_layer;
    const Activation act = spec_.activations[i];
    if (ordered) {
      // The bias and ReLU (or the bias alone) in the last product's own pass over h, with the
      // bits of the pass below; tanh layers keep that pass.
      const bool fused = act != Activation::kTanh;
      const S* b = fused ? params_.data() + off_[i].b : nullptr;
      const bool relu = act == Activation::kRelu;
      const int out = spec_.sizes[i + 1];
      ordered_times(params_.data() + off_[i].w, out, in, h.data(), false, side_here ? nullptr : b,
                    relu);
      if (side_here) ordered_times(params_.data() + side_off_, out, *side, h.data(), true, b, relu);
      if (fused) continue;
    } else {
      h.noalias() = weight(i) * in;
      if (side_here) h.noalias() += side_weight() * (*side);
    }
    switch (act) {  // the bias and the activation in one pass over h
      case Activation::kIdentity: h.colwise() += bias(i); break;
      case Activation::kRelu: h = (h.colwise() + bias(i)).cwiseMax(S(0)); break;
      case Activation::kTanh: h = (h.colwise() + bias(i)).array().tanh(); break;
    }
  }
  return cache.h.back();
}

template <class S>
void MlpT<S>::backward(const Matrix& x, const Matrix* side, const Matrix& dout,
                       MlpCacheT<S>& cache, bool param_grads, Matrix* dside, Matrix* dx,
                       Vector* grads_out) {
  if (grads_out != nullptr) grads_out->resize(params_.size());
  S* const g_base = grads_out != nullptr ? grads_out->data() : grads_.data();
  const int n_layers = num_layers();
  const bool has_side = spec_.side_dim > 0 && side != nullptr;
  // The lowest layer whose pre-activation gradient is needed.
  int lowest = n_layers - 1;
  if (param_grads || dx != nullptr) lowest = 0;
  else if (dside != nullptr && has_side) lowest = spec_.side_layer;
  const bool ordered = kCanOrder<S> && spec_.products == Products::kOrdered;
  cache.d.resize(n_layers);
  cache.g.resize(n_layers);
  const Eigen::Index batch = x.cols();
  for (int i = n_layers - 1; i >= lowest; --i) {
    const Matrix& up = i == n_layers - 1 ? dout : cache.g[i];
    const Matrix& h = cache.h[i];
    Matrix& d = cache.d[i];
    d.resize(h.rows(), batch);
    switch (spec_.activations[i]) {
      case Activation::kIdentity: d = up; break;
      case Activation::kRelu: d.array() = (h.array() > S(0)).select(up.array(), S(0)); break;
      case Activation::kTanh: d = up.array() * (S(1) - h.array().square()); break;
    }
    const Matrix& in = i == 0 ? x : cache.h[i - 1];
    const bool side_here = has_side && i == spec_.side_layer;
    const int out = spec_.sizes[i + 1];
    if (param_grads) {
      if (ordered) {
        ordered_times_transposed<S>(d, in, g_base + off_[i].w);
        if (side_here) ordered_times_transposed<S>(d, *side, g_base + side_off_);
      } else {
        MatrixMap(g_base + off_[i].w, out, spec_.sizes[i]).noalias() = d * in.transpose();
        if (side_here)
          MatrixMap(g_base + side_off_, out, spec_.side_dim).noalias() = d * side->transpose();
      }
      VectorMap(g_base + off_[i].b, out).noalias() = d.rowwise().sum();
    }
    if (side_here && dside != nullptr) {
      dside->resize(spec_.side_dim, batch);
      if (ordered) {
        ordered_transposed_times(params_.data() + side_off_, out, spec_.side_dim, d, *dside);
      } else {
        dside->noalias() = side_weight().transpose() * d;
      }
    }
    Matrix* through = i > lowest ? &cache.g[i - 1] : (i == 0 ? dx : nullptr);
    if (through != nullptr) {  // the gradient w.r.t. this layer's input
      through->resize(spec_.sizes[i], batch);
      if (ordered) {
        ordered_transposed_times(params_.data() + off_[i].w, out, spec_.sizes[i], d, *through);
      } else {
        through->noalias() = weight(i).transpose() * d;
      }
    }
  }
}

template <class S>
typename MlpT<S>::ConstMatrixMap MlpT<S>::weight(int i) const {
  return ConstMatrixMap(params_.data() + off_[i].w, spec_.sizes[i + 1], spec_.sizes[i]);
}
template <class S>
typename MlpT<S>::ConstVectorMap MlpT<S>::bias(int i) const {
  return ConstVectorMap(params_.data() + off_[i].b, spec_.sizes[i + 1]);
}
template <class S>
typename MlpT<S>::ConstMatrixMap MlpT<S>::side_weight() const {
  return ConstMatrixMap(params_.data() + side_off_, spec_.sizes[spec_.side_layer + 1],
                        spec_.side_dim);
}
template <class S>
typename MlpT<S>::MatrixMap MlpT<S>::weight(int i) {
  return MatrixMap(params_.data() + off_[i].w, spec_.sizes[i + 1], spec_.sizes[i]);
}
template <class S>
typename MlpT<S>::VectorMap MlpT<S>::bias(int i) {
  return VectorMap(params_.data() + off_[i].b, spec_.sizes[i + 1]);
}
template <class S>
typename MlpT<S>::MatrixMap MlpT<S>::side_weight() {
  return MatrixMap(params_.data() + side_off_, spec_.sizes[spec_.side_layer + 1], spec_.side_dim);
}
template <class S>
typename MlpT<S>::MatrixMap MlpT<S>::weight_grad(int i) {
  return MatrixMap(grads_.data() + off_[i].w, spec_.sizes[i + 1], spec_.sizes[i]);
}
template <class S>
typename MlpT<S>::VectorMap MlpT<S>::bias_grad(int i) {
  return VectorMap(grads_.data() + off_[i].b, spec_.sizes[i + 1]);
}
template <class S>
typename MlpT<S>::MatrixMap MlpT<S>::side_weight_grad() {
  return MatrixMap(grads_.data() + side_off_, spec_.sizes[spec_.side_layer + 1], spec_.side_dim);
}

template class MlpT<float>;
template class MlpT<double>;

}  // namespace cdds::nn
