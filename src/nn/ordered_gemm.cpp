#include "cdds/nn/ordered_gemm.hpp"

#include <cmath>
#include <cstring>
#include <initializer_list>
#include <vector>

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#define CDDS_ORDERED_GEMM_X86 1
#endif
// The tiles' loops over registers, unrolled so that the accumulators stay in registers.
#define CDDS_UNROLL _Pragma("GCC unroll 16")
// Every function of a region compiled for an instruction set beyond the build's (GCC's and
// clang's spellings).
#if defined(__clang__)
#define CDDS_TARGET_BEGIN(isa) \
  _Pragma(CDDS_STR(clang attribute push(__attribute__((target(isa))), apply_to = function)))
#define CDDS_TARGET_END _Pragma("clang attribute pop")
#else
#define CDDS_TARGET_BEGIN(isa) _Pragma("GCC push_options") _Pragma(CDDS_STR(GCC target(isa)))
#define CDDS_TARGET_END _Pragma("GCC pop_options")
#endif
#define CDDS_STR(x) #x

namespace cdds::nn {

namespace {

// What follows the sums: start from C or from 0, then optionally + bias[i] and max(0, .).
struct Finish {
  bool accumulate = false;
  const float* bias = nullptr;  // m entries, or none
  bool relu = false;
  // The same for the rows from i on.
  Finish rows(int i) const { return {accumulate, bias != nullptr ? bias + i : nullptr, relu}; }
};

// max(0, x) as Eigen's cwiseMax(0) and std::max(x, 0) give it: x itself when x is -0 or NaN.
inline float relu(float x) { return 0.0f > x ? 0.0f : x; }

// The definition of the order: what every vector path must reproduce bit for bit.
void gemm_portable(int m, int n, int k, const float* a, int lda, const float* b,
                   std::ptrdiff_t b_row, std::ptrdiff_t b_col, float* c, int ldc, Finish fin) {
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < m; ++i) {
      float s = fin.accumulate ? c[std::ptrdiff_t(j) * ldc + i] : 0.0f;
      for (int kk = 0; kk < k; ++kk)
        s = std::fma(a[std::ptrdiff_t(kk) * lda + i], b[kk * b_row + j * b_col], s);
      if (fin.bias != nullptr) s = s + fin.bias[i];
      if (fin.bias != nullptr && fin.relu) s = relu(s);
      c[std::ptrdiff_t(j) * ldc + i] = s;
    }
}

// at (cols x rows, leading dimension ldt) = the transpose of a (rows x cols, lda).
void transpose_portable(const float* a, int rows, int cols, int lda, float* at, int ldt) {
  for (int c = 0; c < cols; ++c)
    for (int r = 0; r < rows; ++r) at[c + std::ptrdiff_t(r) * ldt] = a[r + std::ptrdiff_t(c) * lda];
}

}  // namespace

#ifdef CDDS_ORDERED_GEMM_X86
CDDS_TARGET_BEGIN("avx512f")
namespace avx512 {
struct V {
  using Reg = __m512;
  static constexpr int kW = 16;
  static __mmask16 mask(int n) { return static_cast<__mmask16>((1u << n) - 1u); }
  static Reg zero() { return _mm512_setzero_ps(); }
  static Reg load(const float* p) { return _mm512_loadu_ps(p); }
  static Reg load_n(const float* p, int n) { return _mm512_maskz_loadu_ps(mask(n), p); }
  static void store(float* p, Reg x) { _mm512_storeu_ps(p, x); }
  static void store_n(float* p, Reg x, int n) { _mm512_mask_storeu_ps(p, mask(n), x); }
  static Reg broadcast(const float* p) { return _mm512_set1_ps(*p); }
  static Reg fma(Reg x, Reg y, Reg acc) { return _mm512_fmadd_ps(x, y, acc); }
  static Reg add(Reg x, Reg y) { return _mm512_add_ps(x, y); }
  // (0 > x) ? 0 : x; the zero-masked form, as GCC 12 warns of _mm512_max_ps's undefined source
  static Reg relu(Reg x) { return _mm512_maskz_max_ps(0xFFFF, _mm512_setzero_ps(), x); }
};
// 4 x 6 accumulators, 4 vectors of A and a broadcast: 29 of the 32 registers (the fastest of
// 2x8, 2x12, 3x8, 4x4 and 4x6 at 128 x 64 x 128, 199 GFLOP/s on one core of an AMD EPYC); a
// block of at most 16 rows takes 16 columns at a time.
constexpr int kNV = 4, kNR = 6, kNR1 = 16;
#include "ordered_gemm_tiles.inc"
}  // namespace avx512
CDDS_TARGET_END

CDDS_TARGET_BEGIN("avx2,fma")
namespace avx2 {
struct V {
  using Reg = __m256;
  static constexpr int kW = 8;
  static __m256i mask(int n) {
    return _mm256_cmpgt_epi32(_mm256_set1_epi32(n), _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7));
  }
  static Reg zero() { return _mm256_setzero_ps(); }
  static Reg load(const float* p) { return _mm256_loadu_ps(p); }
  static Reg load_n(const float* p, int n) { return _mm256_maskload_ps(p, mask(n)); }
  static void store(float* p, Reg x) { _mm256_storeu_ps(p, x); }
  static void store_n(float* p, Reg x, int n) { _mm256_maskstore_ps(p, mask(n), x); }
  static Reg broadcast(const float* p) { return _mm256_set1_ps(*p); }
  static Reg fma(Reg x, Reg y, Reg acc) { return _mm256_fmadd_ps(x, y, acc); }
  static Reg add(Reg x, Reg y) { return _mm256_add_ps(x, y); }
  static Reg relu(Reg x) { return _mm256_max_ps(_mm256_setzero_ps(), x); }  // (0 > x) ? 0 : x
};
// 3 x 4 accumulators, 3 vectors of A and a broadcast: the 16 registers.
constexpr int kNV = 3, kNR = 4, kNR1 = 8;
#include "ordered_gemm_tiles.inc"

// As transpose_portable, 8 x 8 blocks in registers.
void transpose(const float* a, int rows, int cols, int lda, float* at, int ldt) {
  int c0 = 0;
  for (; c0 + 8 <= cols; c0 += 8) {
    int r0 = 0;
    for (; r0 + 8 <= rows; r0 += 8) {
      __m256 x[8], y[8];
      for (int i = 0; i < 8; ++i) x[i] = _mm256_loadu_ps(a + r0 + std::ptrdiff_t(c0 + i) * lda);
      for (int i = 0; i < 8; i += 2) {
        y[i] = _mm256_unpacklo_ps(x[i], x[i + 1]);
        y[i + 1] = _mm256_unpackhi_ps(x[i], x[i + 1]);
      }
      for (int i = 0; i < 8; i += 4) {
        x[i] = _mm256_shuffle_ps(y[i], y[i + 2], 0x44);
        x[i + 1] = _mm256_shuffle_ps(y[i], y[i + 2], 0xEE);
        x[i + 2] = _mm256_shuffle_ps(y[i + 1], y[i + 3], 0x44);
        x[i + 3] = _mm256_shuffle_ps(y[i + 1], y[i + 3], 0xEE);
      }
      for (int i = 0; i < 4; ++i) {
        y[i] = _mm256_permute2f128_ps(x[i], x[i + 4], 0x20);
        y[i + 4] = _mm256_permute2f128_ps(x[i], x[i + 4], 0x31);
      }
      for (int i = 0; i < 8; ++i) _mm256_storeu_ps(at + c0 + std::ptrdiff_t(r0 + i) * ldt, y[i]);
    }
    transpose_portable(a + r0 + std::ptrdiff_t(c0) * lda, rows - r0, 8, lda,
                       at + std::ptrdiff_t(r0) * ldt + c0, ldt);
  }
  transpose_portable(a + std::ptrdiff_t(c0) * lda, rows, cols - c0, lda, at + c0, ldt);
}
}  // namespace avx2
CDDS_TARGET_END
#endif

namespace {

using GemmFn = void (*)(int, int, int, const float*, int, const float*, std::ptrdiff_t,
                        std::ptrdiff_t, float*, int, Finish);
using FewRowsFn = void (*)(int, int, int, const float*, int, const float*, std::ptrdiff_t, float*,
                           int, Finish);
using TransposeFn = void (*)(const float*, int, int, int, float*, int);

// One instruction set's functions; few_rows is null where the general tiles serve as well.
struct Path {
  const char* isa = nullptr;
  GemmFn gemm = nullptr;
  FewRowsFn few_rows = nullptr;
  TransposeFn transpose = transpose_portable;
};

// Products of at most this many rows take the column-vector route (gemm_few_rows).
constexpr int kFewRows = 4;

// A leading dimension of 8 more than a multiple of 16 for the transposes' buffers: rows 2 KiB
// apart and more would otherwise alias in the store buffer (a 128 x 128 transpose took 5.6
// instead of 1.2 us).
int padded(int rows) { return (rows + 15) / 16 * 16 + 8; }

Path path(const char* isa) {
  Path p;
  if (std::strcmp(isa, "portable") == 0) {
    p.isa = "portable";
    p.gemm = gemm_portable;
  }
#ifdef CDDS_ORDERED_GEMM_X86
  __builtin_cpu_init();
  if (std::strcmp(isa, "avx512") == 0 && __builtin_cpu_supports("avx512f"))
    p = {"avx512", avx512::gemm, avx512::gemm_few_rows, avx2::transpose};
  if (std::strcmp(isa, "avx2") == 0 && __builtin_cpu_supports("avx2") &&
      __builtin_cpu_supports("fma"))
    p = {"avx2", avx2::gemm, avx2::gemm_few_rows, avx2::transpose};
#endif
  return p;
}

// Chosen on first use (not at static initialisation, whose order across files is unspecified).
const Path& chosen() {
  static const Path p = [] {
    for (const char* isa : {"avx512", "avx2"})
      if (path(isa).gemm != nullptr) return path(isa);
    return path("portable");
  }();
  return p;
}

void run(const Path& p, int m, int n, int k, const float* a, int lda, const float* b,
         std::ptrdiff_t b_row, std::ptrdiff_t b_col, float* c, int ldc, Finish fin) {
  if (m > kFewRows || p.few_rows == nullptr) {
    p.gemm(m, n, k, a, lda, b, b_row, b_col, c, ldc, fin);
    return;
  }
  // The few-rows route reads B's rows as vectors: B itself if they are contiguous, else its
  // transpose in a buffer of this thread.
  if (b_col == 1) {
    p.few_rows(m, n, k, a, lda, b, b_row, c, ldc, fin);
    return;
  }
  thread_local std::vector<float> bt;
  const int ldt = padded(n);
  if (bt.size() < std::size_t(ldt) * std::size_t(k)) bt.resize(std::size_t(ldt) * k);
  if (b_row == 1) {
    p.transpose(b, k, n, int(b_col), bt.data(), ldt);
  } else {
    for (int kk = 0; kk < k; ++kk)
      for (int j = 0; j < n; ++j) bt[j + std::size_t(kk) * ldt] = b[kk * b_row + j * b_col];
  }
  p.few_rows(m, n, k, a, lda, bt.data(), ldt, c, ldc, fin);
}

}  // namespace

void ordered_gemm(int m, int n, int k, const float* a, int lda, const float* b,
                  std::ptrdiff_t b_row, std::ptrdiff_t b_col, float* c, int ldc, bool accumulate) {
  run(chosen(), m, n, k, a, lda, b, b_row, b_col, c, ldc, {accumulate});
}

void ordered_gemm_bias(int m, int n, int k, const float* a, int lda, const float* b,
                       std::ptrdiff_t b_row, std::ptrdiff_t b_col, float* c, int ldc,
                       bool accumulate, const float* bias, bool relu) {
  run(chosen(), m, n, k, a, lda, b, b_row, b_col, c, ldc, {accumulate, bias, relu});
}

void ordered_gemm_at(int m, int n, int k, const float* a, int lda, const float* b,
                     std::ptrdiff_t b_row, std::ptrdiff_t b_col, float* c, int ldc,
                     bool accumulate) {
  const Path& p = chosen();
  const int ldt = padded(m);
  thread_local std::vector<float> at;
  if (at.size() < std::size_t(ldt) * std::size_t(k)) at.resize(std::size_t(ldt) * k);
  p.transpose(a, k, m, lda, at.data(), ldt);
  run(p, m, n, k, at.data(), ldt, b, b_row, b_col, c, ldc, {accumulate});
}

const char* ordered_gemm_isa() { return chosen().isa; }

bool ordered_gemm_on(const char* isa, int m, int n, int k, const float* a, int lda, const float* b,
                     std::ptrdiff_t b_row, std::ptrdiff_t b_col, float* c, int ldc,
                     bool accumulate, const float* bias, bool relu) {
  const Path p = path(isa);
  if (p.gemm == nullptr) return false;
  run(p, m, n, k, a, lda, b, b_row, b_col, c, ldc, {accumulate, bias, relu});
  return true;
}

}  // namespace cdds::nn
