#include "cdds/nn/adam.hpp"

#include <gtest/gtest.h>

#include <cmath>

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
