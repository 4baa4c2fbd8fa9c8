#include "cdds/nn/adam.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

using cdds::nn::Adam;
using cdds::nn::AdamSpec;

TEST(Adam, TwoStepsMatchAHandComputation) {
  AdamSpec spec;
  spec.lr = 0.1;
  spec.beta1 = 0.9;
  spec.beta2 = 0.999;
  spec.eps = 1e-8;
  Adam adam(spec, 2);
  Eigen::VectorXf p(2), g(2);
  p << 1.0f, -2.0f;
  g << 0.5f, -4.0f;
  adam.step(p, g);
  // Step 1: m = 0.1 g, v = 0.001 g^2; m_hat = g, v_hat = g^2: p -= lr * g / (|g| + eps).
  EXPECT_NEAR(p[0], 1.0 - 0.1 * 0.5 / (0.5 + 1e-8), 1e-6);
  EXPECT_NEAR(p[1], -2.0 + 0.1 * 4.0 / (4.0 + 1e-8), 1e-6);
  Eigen::VectorXf g2(2);
  g2 << -1.0f, 2.0f;
  const Eigen::VectorXf before = p;
  adam.step(p, g2);
  for (int i = 0; i < 2; ++i) {
    const double m = 0.9 * (0.1 * g[i]) + 0.1 * g2[i];
    const double v = 0.999 * (0.001 * g[i] * g[i]) + 0.001 * g2[i] * g2[i];
    const double mhat = m / (1 - 0.81), vhat = v / (1 - 0.999 * 0.999);
    EXPECT_NEAR(p[i], before[i] - 0.1 * mhat / (std::sqrt(vhat) + 1e-8), 1e-5) << i;
  }
  EXPECT_EQ(adam.steps(), 2);
}

TEST(Adam, ClipGradNormScalesTheJointNorm) {
  Eigen::VectorXf a(2), b(1);
  a << 3, 0;
  b << 4;
  const double norm = cdds::nn::clip_grad_norm(a, b, 1.0);
  EXPECT_NEAR(norm, 5.0, 1e-6);
  EXPECT_NEAR(std::sqrt(a.squaredNorm() + b.squaredNorm()), 1.0, 1e-5);
  EXPECT_NEAR(a[0] / b[0], 0.75, 1e-6);
  Eigen::VectorXf c(1), empty;
  c << 0.5f;
  cdds::nn::clip_grad_norm(c, empty, 1.0);
  EXPECT_EQ(c[0], 0.5f);  // under the limit: untouched
}

// Td3 splits the actor's step over two threads at a multiple of kRangeAlign: every size from
// one vector's worth to the actors' (20,098 parameters, a 2-element tail), steps 1-3, and
// cuts at each aligned place give step()'s bits for the parameters and both moments.
TEST(Adam, RangesCutAtAlignedPlacesGiveTheWholeStepsBits) {
  const Eigen::Index align = Adam::kRangeAlign;
  for (Eigen::Index n : {Eigen::Index(17), Eigen::Index(64), Eigen::Index(133), Eigen::Index(1000),
                         Eigen::Index(20098)}) {
    for (Eigen::Index cut = 0; cut <= n; cut += (n > 200 ? 37 * align : align)) {
      Eigen::VectorXf p = Eigen::VectorXf::Random(n), q = p;
      Adam whole(AdamSpec{}, n), split(AdamSpec{}, n);
      for (int t = 0; t < 3; ++t) {
        const Eigen::VectorXf g = Eigen::VectorXf::Random(n) * float(t + 1);
        whole.step(p, g);
        split.begin_step();
        split.step_range(q, g, cut, n - cut);  // the halves in either order
        split.step_range(q, g, 0, cut);
      }
      ASSERT_EQ(0, std::memcmp(p.data(), q.data(), sizeof(float) * size_t(n))) << n << " " << cut;
      ASSERT_EQ(0, std::memcmp(whole.first_moment().data(), split.first_moment().data(),
                               sizeof(float) * size_t(n)));
      ASSERT_EQ(0, std::memcmp(whole.second_moment().data(), split.second_moment().data(),
                               sizeof(float) * size_t(n)));
      EXPECT_EQ(split.steps(), 3);
    }
  }
}
