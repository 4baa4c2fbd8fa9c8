// nn::ordered_gemm: every instruction set gives the same bits as the portable definition of the
// order, the products are right (against double sums), A^T B equals the product with an
// explicitly transposed A, and the bias and ReLU pass gives the bits of Eigen's separate one.
#include "cdds/nn/ordered_gemm.hpp"

#include <gtest/gtest.h>

#include <Eigen/Core>

#include <cmath>
#include <cstring>
#include <random>
#include <string>
#include <vector>

using cdds::nn::ordered_gemm;
using cdds::nn::ordered_gemm_at;
using cdds::nn::ordered_gemm_on;

namespace {

struct Case {
  int m, n, k, lda, ldc, ldb;
  bool b_transposed, accumulate;
};

// Shapes around every tile and vector edge (1 to 70 rows, 1 to 40 columns), with padded
// leading dimensions, both layouts of B, and both = and +=.
std::vector<Case> cases() {
  std::mt19937 g(7);
  std::vector<Case> out;
  for (int t = 0; t < 300; ++t) {
    Case c;
    c.m = 1 + int(g() % 70);
    c.n = 1 + int(g() % 40);
    c.k = int(g() % 45);
    c.lda = c.m + int(g() % 3);
    c.ldc = c.m + int(g() % 3);
    c.b_transposed = g() % 2;
    c.accumulate = g() % 2;
    c.ldb = (c.b_transposed ? c.n : std::max(c.k, 1)) + int(g() % 3);
    out.push_back(c);
  }
  out.push_back({128, 64, 128, 128, 128, 128, false, false});  // a hidden layer, half a batch
  out.push_back({1, 64, 128, 1, 1, 128, false, false});        // a critic's output layer
  out.push_back({128, 27, 64, 128, 128, 27, true, false});     // a first layer's weight gradient
  return out;
}

std::vector<float> random_vector(std::mt19937& g, size_t n) {
  std::normal_distribution<float> normal;
  std::vector<float> v(n);
  for (float& x : v) x = normal(g);
  return v;
}

}  // namespace

TEST(OrderedGemm, EveryInstructionSetGivesThePortableBits) {
  std::mt19937 g(11);
  int compared = 0;
  for (const Case& c : cases()) {
    const std::vector<float> a = random_vector(g, size_t(c.lda) * std::max(c.k, 1));
    const std::vector<float> b =
        random_vector(g, size_t(c.ldb) * (c.b_transposed ? std::max(c.k, 1) : c.n));
    const std::vector<float> c0 = random_vector(g, size_t(c.ldc) * c.n);
    const std::ptrdiff_t b_row = c.b_transposed ? c.ldb : 1, b_col = c.b_transposed ? 1 : c.ldb;
    std::vector<float> want = c0;
    ASSERT_TRUE(ordered_gemm_on("portable", c.m, c.n, c.k, a.data(), c.lda, b.data(), b_row, b_col,
                                want.data(), c.ldc, c.accumulate));
    // The product itself, summed in double: the float sums stay within a few ulps of it.
    for (int j = 0; j < c.n; ++j)
      for (int i = 0; i < c.m; ++i) {
        double s = c.accumulate ? c0[size_t(j) * c.ldc + i] : 0.0, mag = std::abs(s);
        for (int kk = 0; kk < c.k; ++kk) {
          const double p = double(a[size_t(kk) * c.lda + i]) * b[kk * b_row + j * b_col];
          s += p;
          mag += std::abs(p);
        }
        ASSERT_NEAR(want[size_t(j) * c.ldc + i], s, 1e-5 * (1 + mag))
            << c.m << "x" << c.n << "x" << c.k;
      }
    // The padding between columns of C is never written.
    for (int j = 0; j < c.n; ++j)
      for (int i = c.m; i < c.ldc; ++i)
        ASSERT_EQ(want[size_t(j) * c.ldc + i], c0[size_t(j) * c.ldc + i]);
    for (const char* isa : {"avx512", "avx2"}) {
      std::vector<float> got = c0;
      if (!ordered_gemm_on(isa, c.m, c.n, c.k, a.data(), c.lda, b.data(), b_row, b_col, got.data(),
                           c.ldc, c.accumulate))
        continue;  // this CPU lacks it
      ++compared;
      ASSERT_EQ(std::memcmp(got.data(), want.data(), sizeof(float) * got.size()), 0)
          << isa << " " << c.m << "x" << c.n << "x" << c.k << (c.accumulate ? " +=" : " =");
    }
    std::vector<float> chosen = c0;
    ordered_gemm(c.m, c.n, c.k, a.data(), c.lda, b.data(), b_row, b_col, chosen.data(), c.ldc,
                 c.accumulate);
    ASSERT_EQ(std::memcmp(chosen.data(), want.data(), sizeof(float) * want.size()), 0);
  }
  std::printf("ordered_gemm runs on %s here; %d vector products compared\n",
              cdds::nn::ordered_gemm_isa(), compared);
}

TEST(OrderedGemm, TransposedAGivesTheBitsOfTheExplicitTranspose) {
  std::mt19937 g(3);
  for (const Case& c : cases()) {
    if (c.k == 0) continue;
    // A is k x m here (lda >= k); At, its transpose, m x k.
    const int lda = c.k + int(g() % 3);
    const std::vector<float> a = random_vector(g, size_t(lda) * c.m);
    std::vector<float> at(size_t(c.m) * c.k);
    for (int i = 0; i < c.m; ++i)
      for (int kk = 0; kk < c.k; ++kk) at[size_t(kk) * c.m + i] = a[size_t(i) * lda + kk];
    const std::vector<float> b = random_vector(g, size_t(c.k) * c.n);
    const std::vector<float> c0 = random_vector(g, size_t(c.m) * c.n);
    std::vector<float> want = c0, got = c0;
    ordered_gemm(c.m, c.n, c.k, at.data(), c.m, b.data(), 1, c.k, want.data(), c.m, c.accumulate);
    ordered_gemm_at(c.m, c.n, c.k, a.data(), lda, b.data(), 1, c.k, got.data(), c.m, c.accumulate);
    ASSERT_EQ(std::memcmp(got.data(), want.data(), sizeof(float) * got.size()), 0)
        << c.m << "x" << c.n << "x" << c.k;
  }
}

TEST(OrderedGemm, AnUnknownInstructionSetIsRefused) {
  float a = 1, b = 2, c = 3;
  EXPECT_FALSE(ordered_gemm_on("sse9", 1, 1, 1, &a, 1, &b, 1, 1, &c, 1, false));
  EXPECT_EQ(c, 3.0f);
  EXPECT_TRUE(ordered_gemm_on("portable", 1, 1, 1, &a, 1, &b, 1, 1, &c, 1, true));
  EXPECT_EQ(c, 5.0f);
}

TEST(OrderedGemm, TheBiasAndReluPassGivesTheBitsOfASeparatePass) {
  // ordered_gemm_bias (a layer's bias and ReLU in the product's last pass) against the product
  // followed by Eigen's pass, h = (h + b).cwiseMax(0), on every instruction set; with -0 and
  // negative sums among the outputs.
  std::mt19937 g(5);
  for (const Case& c : cases()) {
    const std::vector<float> a = random_vector(g, size_t(c.lda) * std::max(c.k, 1));
    const std::vector<float> b =
        random_vector(g, size_t(c.ldb) * (c.b_transposed ? std::max(c.k, 1) : c.n));
    std::vector<float> bias = random_vector(g, size_t(c.m));
    bias[0] = -0.0f;
    const std::vector<float> c0 = random_vector(g, size_t(c.ldc) * c.n);
    const std::ptrdiff_t b_row = c.b_transposed ? c.ldb : 1, b_col = c.b_transposed ? 1 : c.ldb;
    for (const bool relu : {false, true}) {
      std::vector<float> want = c0;
      ordered_gemm_on("portable", c.m, c.n, c.k, a.data(), c.lda, b.data(), b_row, b_col,
                      want.data(), c.ldc, c.accumulate);
      Eigen::Map<Eigen::MatrixXf, 0, Eigen::OuterStride<>> w(want.data(), c.m, c.n,
                                                            Eigen::OuterStride<>(c.ldc));
      const Eigen::Map<const Eigen::VectorXf> bv(bias.data(), c.m);
      if (relu) w = (w.colwise() + bv).cwiseMax(0.0f);
      else w.colwise() += bv;
      for (const char* isa : {"portable", "avx512", "avx2"}) {
        std::vector<float> got = c0;
        if (!ordered_gemm_on(isa, c.m, c.n, c.k, a.data(), c.lda, b.data(), b_row, b_col,
                             got.data(), c.ldc, c.accumulate, bias.data(), relu))
          continue;
        ASSERT_EQ(std::memcmp(got.data(), want.data(), sizeof(float) * got.size()), 0)
            << isa << " " << c.m << "x" << c.n << "x" << c.k << (relu ? " relu" : "");
      }
    }
  }
}
