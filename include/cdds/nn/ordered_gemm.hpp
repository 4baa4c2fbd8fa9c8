// A matrix product whose every output is summed in one fixed order, whatever the vector width:
//     C(i, j) = fma(A(i, k-1), B(k-1, j), ... fma(A(i, 1), B(1, j), fma(A(i, 0), B(0, j), c0)))
// with c0 = 0, or C(i, j) itself when accumulating. Vectors run along i only, so AVX-512, AVX2
// and plain C++ (std::fma) give the same bits; the widest the CPU has is picked at run time.
// Eigen's product blocks k by the vector width and the cache, so its sums (and trained
// weights) depend on the instruction set. docs/td3.md ("Ordered products") has the figures.
#pragma once

#include <cstddef>

namespace cdds::nn {

// C (m x n, column-major, leading dimension ldc) = or += A (m x k, column-major, lda) times B,
// where B(kk, j) is b[kk * b_row + j * b_col]: b_row = 1, b_col = ldb for a column-major B;
// b_row = ldb, b_col = 1 for the transpose of a column-major matrix. C may not overlap A or B.
void ordered_gemm(int m, int n, int k, const float* a, int lda, const float* b,
                  std::ptrdiff_t b_row, std::ptrdiff_t b_col, float* c, int ldc, bool accumulate);

// The same, then C(i, j) = C(i, j) + bias[i] and, if relu, max(0, C(i, j)) (x itself for -0 and
// NaN, as Eigen's cwiseMax(0)): a layer's bias and activation in the product's last pass, with
// the bits of the separate pass.
void ordered_gemm_bias(int m, int n, int k, const float* a, int lda, const float* b,
                       std::ptrdiff_t b_row, std::ptrdiff_t b_col, float* c, int ldc,
                       bool accumulate, const float* bias, bool relu);

// The same with the transpose of A: C = or += A^T B, A (k x m, column-major, lda). A is first
// transposed into a buffer of the calling thread (allocated on its first use).
void ordered_gemm_at(int m, int n, int k, const float* a, int lda, const float* b,
                     std::ptrdiff_t b_row, std::ptrdiff_t b_col, float* c, int ldc,
                     bool accumulate);

// The instruction set ordered_gemm runs on this CPU: "avx512", "avx2" or "portable".
const char* ordered_gemm_isa();

// For tests: the same product (with ordered_gemm_bias's bias and relu when bias is given) on a
// named path ("avx512", "avx2", "portable"); false (and C untouched) if this CPU or build lacks
// it.
bool ordered_gemm_on(const char* isa, int m, int n, int k, const float* a, int lda, const float* b,
                     std::ptrdiff_t b_row, std::ptrdiff_t b_col, float* c, int ldc,
                     bool accumulate, const float* bias = nullptr, bool relu = false);

}  // namespace cdds::nn
