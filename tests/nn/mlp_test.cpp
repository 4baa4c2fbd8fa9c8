// Gradient checks of the MLP layers against central finite differences in double precision, and
// the properties of the initialisation and of the parameter layout.
#include "cdds/nn/mlp.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

using cdds::Rng;
using cdds::nn::Activation;
using cdds::nn::Init;
using cdds::nn::MlpCacheT;
using cdds::nn::MlpSpec;
using cdds::nn::MlpT;
using Md = Eigen::MatrixXd;
using Vd = Eigen::VectorXd;

namespace {

Md random_matrix(Rng& rng, int r, int c, double scale = 1.0) {
  Md m(r, c);
  for (int j = 0; j < c; ++j)
    for (int i = 0; i < r; ++i) m(i, j) = scale * rng.uniform(-1.0, 1.0);
  return m;
}

double rel_error(const Vd& a, const Vd& b) {
  const double denom = std::max({a.norm(), b.norm(), 1e-12});
  return (a - b).norm() / denom;
}

// L = sum(R .* f(x, side)); checks d L / d params, d L / d x and d L / d side.
void check_gradients(const MlpSpec& spec, uint64_t seed) {
  Rng rng(seed);
  MlpT<double> net(spec);
  net.init(rng);
  const int batch = 5;
  const Md x = random_matrix(rng, spec.input_dim(), batch, 2.0);
  const Md side = random_matrix(rng, std::max(spec.side_dim, 1), batch, 1.0);
  const Md* sp = spec.side_dim > 0 ? &side : nullptr;
  const Md r = random_matrix(rng, spec.output_dim(), batch);
  MlpCacheT<double> cache;
  auto loss = [&](const Md& xx, const Md* ss) {
    MlpCacheT<double> c;
    return r.cwiseProduct(net.forward(xx, ss, c)).sum();
  };
  net.forward(x, sp, cache);
  Md dx, dside;
  net.backward(x, sp, r, cache, true, spec.side_dim > 0 ? &dside : nullptr, &dx);
  const double h = 1e-6;
  // Parameters.
  Vd numeric(net.params().size());
  for (Eigen::Index k = 0; k < net.params().size(); ++k) {
    const double keep = net.params()[k];
    net.params()[k] = keep + h;
    const double lp = loss(x, sp);
    net.params()[k] = keep - h;
    const double lm = loss(x, sp);
    net.params()[k] = keep;
    numeric[k] = (lp - lm) / (2 * h);
  }
  EXPECT_LT(rel_error(net.grads(), numeric), 1e-5) << spec.describe();
  // Input.
  Vd nx(x.size());
  for (Eigen::Index k = 0; k < x.size(); ++k) {
    Md xp = x, xm = x;
    xp.data()[k] += h;
    xm.data()[k] -= h;
    nx[k] = (loss(xp, sp) - loss(xm, sp)) / (2 * h);
  }
  EXPECT_LT(rel_error(Eigen::Map<const Vd>(dx.data(), dx.size()), nx), 1e-5) << spec.describe();
  // Side input.
  if (spec.side_dim > 0) {
    Vd ns(side.size());
    for (Eigen::Index k = 0; k < side.size(); ++k) {
      Md sp_ = side, sm = side;
      sp_.data()[k] += h;
      sm.data()[k] -= h;
      ns[k] = (loss(x, &sp_) - loss(x, &sm)) / (2 * h);
    }
    EXPECT_LT(rel_error(Eigen::Map<const Vd>(dside.data(), dside.size()), ns), 1e-5)
        << spec.describe();
  }
}

MlpSpec make(std::vector<int> sizes, std::vector<Activation> acts, int side_dim = 0,
             int side_layer = 0) {
  MlpSpec s;
  s.sizes = std::move(sizes);
  s.activations = std::move(acts);
  s.side_dim = side_dim;
  s.side_layer = side_layer;
  return s;
}

}  // namespace

TEST(MlpGradients, LinearIdentity) { check_gradients(make({4, 3}, {Activation::kIdentity}), 1); }
TEST(MlpGradients, LinearRelu) { check_gradients(make({4, 6}, {Activation::kRelu}), 2); }
TEST(MlpGradients, LinearTanh) { check_gradients(make({4, 3}, {Activation::kTanh}), 3); }
TEST(MlpGradients, SideInputAtFirstLayer) {
  check_gradients(make({4, 5}, {Activation::kRelu}, 2, 0), 4);
}

TEST(MlpGradients, FullActorShape) {
  check_gradients(make({7, 16, 12, 8, 8, 2}, {Activation::kRelu, Activation::kRelu,
                                              Activation::kRelu, Activation::kRelu,
                                              Activation::kTanh}),
                  5);
}

TEST(MlpGradients, FullPaperCriticShape) {
  // obs-16, then 16->12 plus act->12 summed, relu, 12-12, relu, 12-1 (the paper's structure).
  check_gradients(make({7, 16, 12, 12, 1},
                       {Activation::kRelu, Activation::kRelu, Activation::kRelu,
                        Activation::kIdentity},
                       2, 1),
                  6);
}

TEST(MlpGradients, InputOnlyBackwardMatchesFullBackward) {
  MlpSpec spec = make({5, 8, 6, 1}, {Activation::kRelu, Activation::kRelu, Activation::kIdentity},
                      2, 1);
  Rng rng(7);
  MlpT<double> net(spec);
  net.init(rng);
  const Md x = random_matrix(rng, 5, 4), a = random_matrix(rng, 2, 4), r = random_matrix(rng, 1, 4);
  MlpCacheT<double> c1, c2;
  Md da_full, da_only, dx;
  net.forward(x, &a, c1);
  net.backward(x, &a, r, c1, true, &da_full, &dx);
  const Vd grads = net.grads();
  net.forward(x, &a, c2);
  net.grads().setConstant(42.0);
  net.backward(x, &a, r, c2, false, &da_only, nullptr);
  EXPECT_EQ((da_full - da_only).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_TRUE((net.grads().array() == 42.0).all()) << "param_grads=false must not touch grads";
  EXPECT_GT(grads.norm(), 0.0);
}

TEST(MlpInit, TorchDefaultBoundsAreOneOverSqrtFanIn) {
  MlpSpec spec = make({100, 50, 1}, {Activation::kRelu, Activation::kIdentity}, 4, 1);
  spec.side_separate = true;
  MlpT<float> net(spec);
  Rng rng(3);
  net.init(rng);
  const float b0 = 1.f / std::sqrt(100.f);
  EXPECT_LE(net.weight(0).cwiseAbs().maxCoeff(), b0);
  EXPECT_GT(net.weight(0).cwiseAbs().maxCoeff(), 0.95f * b0);
  EXPECT_LE(net.bias(0).cwiseAbs().maxCoeff(), b0);
  // Separate side layer: W with fan_in 50, Ws and bias with fan_in 4.
  EXPECT_LE(net.weight(1).cwiseAbs().maxCoeff(), 1.f / std::sqrt(50.f));
  EXPECT_GT(net.side_weight().cwiseAbs().maxCoeff(), 1.f / std::sqrt(50.f));
  EXPECT_LE(net.side_weight().cwiseAbs().maxCoeff(), 0.5f);
  // Mean near zero, variance near bound^2 / 3.
  const auto w = net.weight(0);
  const double mean = w.mean();
  const double var = (w.array() - float(mean)).square().mean();
  EXPECT_NEAR(mean, 0.0, 0.003);
  EXPECT_NEAR(var, b0 * b0 / 3.0, 0.05 * b0 * b0 / 3.0);
}

TEST(MlpInit, ConcatSideLayerUsesJointFanIn) {
  MlpSpec spec = make({12, 4}, {Activation::kIdentity}, 4, 0);
  MlpT<float> net(spec);
  Rng rng(5);
  net.init(rng);
  const float bound = 1.f / 4.f;  // 1/sqrt(12 + 4)
  EXPECT_LE(net.side_weight().cwiseAbs().maxCoeff(), bound);
  EXPECT_LE(net.weight(0).cwiseAbs().maxCoeff(), bound);
}

TEST(MlpInit, XavierUniformHasZeroBias) {
  MlpSpec spec = make({10, 6}, {Activation::kTanh});
  spec.init = Init::kXavierUniform;
  MlpT<float> net(spec);
  Rng rng(5);
  net.init(rng);
  EXPECT_EQ(net.bias(0).cwiseAbs().maxCoeff(), 0.f);
  EXPECT_LE(net.weight(0).cwiseAbs().maxCoeff(), std::sqrt(6.f / 16.f));
}

TEST(MlpLayout, ViewsPartitionTheFlatParameterVector) {
  MlpSpec spec = make({3, 4, 2}, {Activation::kRelu, Activation::kTanh}, 2, 1);
  MlpT<float> net(spec);
  EXPECT_EQ(net.params().size(), spec.num_params());
  EXPECT_EQ(spec.num_params(), 4 * 3 + 4 + 2 * 4 + 2 * 2 + 2);
  for (Eigen::Index k = 0; k < net.params().size(); ++k) net.params()[k] = float(k);
  float sum = net.weight(0).sum() + net.bias(0).sum() + net.weight(1).sum() +
              net.side_weight().sum() + net.bias(1).sum();
  const float n = float(net.params().size());
  EXPECT_EQ(sum, n * (n - 1) / 2);
  EXPECT_EQ(net.weight(0).rows(), 4);
  EXPECT_EQ(net.weight(0).cols(), 3);
  EXPECT_EQ(spec.forward_macs(), 12 + 8 + 4);
}

TEST(MlpForward, MatchesAHandComputation) {
  MlpSpec spec = make({2, 2, 1}, {Activation::kRelu, Activation::kTanh});
  MlpT<float> net(spec);
  net.weight(0) << 1, -2, 0.5, 1;
  net.bias(0) << 0.1f, -0.2f;
  net.weight(1) << 2, -1;
  net.bias(1) << 0.3f;
  Eigen::MatrixXf x(2, 1);
  x << 1, 0.5;
  cdds::nn::MlpCache c;
  const auto& y = net.forward(x, nullptr, c);
  // Hidden: relu(1 - 1 + 0.1, 0.5 + 0.5 - 0.2) = (0.1, 0.8); out: tanh(0.2 - 0.8 + 0.3).
  EXPECT_NEAR(y(0, 0), std::tanh(-0.3f), 1e-6f);
}

namespace {

// One forward and full backward of a float network; returns [output; grads; dx; dside].
Eigen::VectorXf float_pass(const MlpSpec& spec, const Eigen::MatrixXf& x,
                           const Eigen::MatrixXf& side, const Eigen::MatrixXf& r) {
  Rng rng(9);
  MlpT<float> net(spec);
  net.init(rng);
  cdds::nn::MlpCache cache;
  const Eigen::MatrixXf y = net.forward(x, &side, cache);
  Eigen::MatrixXf dx, dside;
  net.backward(x, &side, r, cache, true, &dside, &dx);
  Eigen::VectorXf all(y.size() + net.grads().size() + dx.size() + dside.size());
  all << Eigen::Map<const Eigen::VectorXf>(y.data(), y.size()), net.grads(),
      Eigen::Map<const Eigen::VectorXf>(dx.data(), dx.size()),
      Eigen::Map<const Eigen::VectorXf>(dside.data(), dside.size());
  return all;
}

}  // namespace

TEST(MlpProducts, OrderedProductsComputeWhatEigensDo) {
  // A critic with its action at the second layer (the paper's) and one at the first, each
  // with widths off the vector sizes: the ordered pass agrees with Eigen's to float rounding.
  for (const int side_layer : {0, 1}) {
    MlpSpec spec =
        make({7, 37, 19, 1}, {Activation::kRelu, Activation::kTanh, Activation::kIdentity}, 2,
             side_layer);
    Rng rng(4);
    const Eigen::MatrixXf x = random_matrix(rng, 7, 45).cast<float>();
    const Eigen::MatrixXf side = random_matrix(rng, 2, 45).cast<float>();
    const Eigen::MatrixXf r = random_matrix(rng, 1, 45).cast<float>();
    const Eigen::VectorXf eigen = float_pass(spec, x, side, r);
    spec.products = cdds::nn::Products::kOrdered;
    const Eigen::VectorXf ordered = float_pass(spec, x, side, r);
    ASSERT_EQ(eigen.size(), ordered.size());
    EXPECT_LT((eigen - ordered).norm(), 1e-5f * eigen.norm()) << side_layer;
    EXPECT_NE(eigen, ordered);  // and it is another sum: not one bit of difference is unlikely
  }
}

TEST(MlpProducts, AnOrderedForwardOfSomeColumnsGivesTheirBitsOfTheWhole) {
  // Each column is summed on its own, so a batch can be cut anywhere (threads, halves) without
  // changing a bit of the forward pass.
  MlpSpec spec = make({25, 128, 128, 2}, {Activation::kRelu, Activation::kRelu, Activation::kTanh});
  spec.products = cdds::nn::Products::kOrdered;
  Rng rng(2);
  MlpT<float> net(spec);
  net.init(rng);
  const Eigen::MatrixXf x = random_matrix(rng, 25, 128).cast<float>();
  cdds::nn::MlpCache whole, part;
  const Eigen::MatrixXf y = net.forward(x, nullptr, whole);
  for (const int begin : {0, 1, 37, 127}) {
    const Eigen::MatrixXf xs = x.middleCols(begin, 128 - begin);
    const Eigen::MatrixXf ys = net.forward(xs, nullptr, part);
    EXPECT_EQ(std::memcmp(ys.data(), y.data() + 2 * begin, sizeof(float) * ys.size()), 0) << begin;
  }
}

TEST(MlpProducts, NamesRoundTrip) {
  cdds::nn::Products p = cdds::nn::Products::kEigen;
  EXPECT_TRUE(cdds::nn::parse_products("ordered", p));
  EXPECT_EQ(p, cdds::nn::Products::kOrdered);
  EXPECT_STREQ(cdds::nn::products_name(p), "ordered");
  EXPECT_FALSE(cdds::nn::parse_products("blas", p));
  EXPECT_EQ(p, cdds::nn::Products::kOrdered);
}
