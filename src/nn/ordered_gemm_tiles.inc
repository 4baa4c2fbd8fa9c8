// The tiles of ordered_gemm for one instruction set, included by ordered_gemm.cpp inside a
// `#pragma GCC target` region and a namespace that defines V (the vector type Reg, its width kW
// and load / load_n (the first n lanes, the others 0) / store / store_n / zero / broadcast /
// fma) and the tile shape: kNV vectors of rows by kNR columns, kNR1 columns for one vector.
// A tile's NV x NR outputs stay in registers over the whole k.

// Rows [0, rows) and columns [0, NR) of C; the last vector holds rows - (NV - 1) * kW lanes
// when kPartial.
template <int NV, int NR, bool kPartial>
void tile(int rows, int k, const float* a, int lda, const float* b, std::ptrdiff_t b_row,
          std::ptrdiff_t b_col, float* c, int ldc, Finish fin) {
  const int last = kPartial ? rows - (NV - 1) * V::kW : V::kW;
  typename V::Reg acc[NV][NR];
  CDDS_UNROLL for (int j = 0; j < NR; ++j)
    CDDS_UNROLL for (int v = 0; v < NV; ++v) {
      const float* cj = c + std::ptrdiff_t(j) * ldc + v * V::kW;
      if (!fin.accumulate) acc[v][j] = V::zero();
      else acc[v][j] = (kPartial && v == NV - 1) ? V::load_n(cj, last) : V::load(cj);
    }
  for (int kk = 0; kk < k; ++kk) {
    const float* ak = a + std::ptrdiff_t(kk) * lda;
    typename V::Reg av[NV];
    CDDS_UNROLL for (int v = 0; v < NV; ++v)
      av[v] = (kPartial && v == NV - 1) ? V::load_n(ak + v * V::kW, last) : V::load(ak + v * V::kW);
    const float* bk = b + kk * b_row;
    CDDS_UNROLL for (int j = 0; j < NR; ++j) {
      const typename V::Reg bj = V::broadcast(bk + j * b_col);
      CDDS_UNROLL for (int v = 0; v < NV; ++v) acc[v][j] = V::fma(av[v], bj, acc[v][j]);
    }
  }
  if (fin.bias != nullptr) {  // + b, then max(0, .): the bits of Eigen's pass after the product
    CDDS_UNROLL for (int v = 0; v < NV; ++v) {
      const float* bv = fin.bias + v * V::kW;
      const typename V::Reg b = (kPartial && v == NV - 1) ? V::load_n(bv, last) : V::load(bv);
      CDDS_UNROLL for (int j = 0; j < NR; ++j) {
        acc[v][j] = V::add(acc[v][j], b);
        if (fin.relu) acc[v][j] = V::relu(acc[v][j]);
      }
    }
  }
  CDDS_UNROLL for (int j = 0; j < NR; ++j)
    CDDS_UNROLL for (int v = 0; v < NV; ++v) {
      float* cj = c + std::ptrdiff_t(j) * ldc + v * V::kW;
      if (kPartial && v == NV - 1) V::store_n(cj, acc[v][j], last);
      else V::store(cj, acc[v][j]);
    }
}

// The last r < NR columns of a row block: one tile of R == r columns.
template <int NV, int R, bool kPartial>
void last_columns(int r, int rows, int k, const float* a, int lda, const float* b,
                  std::ptrdiff_t b_row, std::ptrdiff_t b_col, float* c, int ldc, Finish fin) {
  if constexpr (R > 0) {
    if (r == R) tile<NV, R, kPartial>(rows, k, a, lda, b, b_row, b_col, c, ldc, fin);
    else last_columns<NV, R - 1, kPartial>(r, rows, k, a, lda, b, b_row, b_col, c, ldc, fin);
  }
}

// The columns [0, n) of one row block, NR at a time, then the rest.
template <int NV, int NR, bool kPartial>
void row_block(int rows, int n, int k, const float* a, int lda, const float* b,
               std::ptrdiff_t b_row, std::ptrdiff_t b_col, float* c, int ldc, Finish fin) {
  int j = 0;
  for (; j + NR <= n; j += NR)
    tile<NV, NR, kPartial>(rows, k, a, lda, b + j * b_col, b_row, b_col,
                           c + std::ptrdiff_t(j) * ldc, ldc, fin);
  last_columns<NV, NR - 1, kPartial>(n - j, rows, k, a, lda, b + j * b_col, b_row, b_col,
                                     c + std::ptrdiff_t(j) * ldc, ldc, fin);
}

// The rows [0, m): blocks of kNV vectors, then one block of 1 to kNV vectors, the last partial.
template <int NV>
void last_rows(int nv, int rows, int n, int k, const float* a, int lda, const float* b,
               std::ptrdiff_t b_row, std::ptrdiff_t b_col, float* c, int ldc, Finish fin) {
  if constexpr (NV > 0) {
    constexpr int kCols = NV == 1 ? kNR1 : kNR;
    if (nv == NV)
      row_block<NV, kCols, true>(rows, n, k, a, lda, b, b_row, b_col, c, ldc, fin);
    else last_rows<NV - 1>(nv, rows, n, k, a, lda, b, b_row, b_col, c, ldc, fin);
  }
}

void gemm(int m, int n, int k, const float* a, int lda, const float* b, std::ptrdiff_t b_row,
          std::ptrdiff_t b_col, float* c, int ldc, Finish fin) {
  constexpr int kRows = kNV * V::kW;
  int i = 0;
  for (; i + kRows <= m; i += kRows)
    row_block<kNV, kNR, false>(kRows, n, k, a + i, lda, b, b_row, b_col, c + i, ldc, fin.rows(i));
  const int r = m - i;
  if (r > 0)
    last_rows<kNV>((r + V::kW - 1) / V::kW, r, n, k, a + i, lda, b, b_row, b_col, c + i, ldc,
                   fin.rows(i));
}

// A product with few rows (m <= kFewRows: the output layers) with its vectors along the
// columns instead: each output is still summed in order over k. bt holds B transposed,
// Bt(j, kk) = bt[j + kk * ldbt]; C's rows go through a buffer, as they are strided.
void gemm_few_rows(int m, int n, int k, const float* a, int lda, const float* bt,
                   std::ptrdiff_t ldbt, float* c, int ldc, Finish fin) {
  constexpr int kNVJ = 8;  // vectors of columns per block: independent sums to hide latency
  constexpr int kCols = kNVJ * V::kW;
  alignas(64) float row[kCols];
  for (int i = 0; i < m; ++i)
    for (int j0 = 0; j0 < n; j0 += kCols) {
      const int cols = n - j0 < kCols ? n - j0 : kCols;
      const int nv = (cols + V::kW - 1) / V::kW;
      typename V::Reg acc[kNVJ];
      for (int j = 0; j < kCols; ++j)
        row[j] = fin.accumulate && j < cols ? c[i + std::ptrdiff_t(j0 + j) * ldc] : 0.0f;
      CDDS_UNROLL for (int v = 0; v < kNVJ; ++v) acc[v] = V::load(row + v * V::kW);
      for (int kk = 0; kk < k; ++kk) {
        const typename V::Reg ai = V::broadcast(a + i + std::ptrdiff_t(kk) * lda);
        const float* bk = bt + j0 + kk * ldbt;
        CDDS_UNROLL for (int v = 0; v < kNVJ; ++v) {
          if (v >= nv) break;
          const int lanes = cols - v * V::kW;
          const typename V::Reg bv =
              lanes >= V::kW ? V::load(bk + v * V::kW) : V::load_n(bk + v * V::kW, lanes);
          acc[v] = V::fma(ai, bv, acc[v]);
        }
      }
      if (fin.bias != nullptr) {
        const typename V::Reg b = V::broadcast(fin.bias + i);
        CDDS_UNROLL for (int v = 0; v < kNVJ; ++v) {
          acc[v] = V::add(acc[v], b);
          if (fin.relu) acc[v] = V::relu(acc[v]);
        }
      }
      CDDS_UNROLL for (int v = 0; v < kNVJ; ++v) V::store(row + v * V::kW, acc[v]);
      for (int j = 0; j < cols; ++j) c[i + std::ptrdiff_t(j0 + j) * ldc] = row[j];
    }
}
