#pragma once
// A CSR matrix's rows padded to one width (the ELLPACK layout of ITPACK; Saad 2003, Sec. 3.4):
// each row holds its entries in the CSR order, then zeros on its own column up to the widest
// row. A product row then runs a fixed number of multiply-adds. In CSR the loop bound changes
// from row to row wherever the liquid's surface or a wall drops a neighbour (on the water drop
// 6,066 of 6,792 rows have 5 entries, 726 have 1-4), and the mispredicted loop exits cost more
// than the arithmetic: PCG's pass over the matrix took 20.1 us in CSR and 13.9 us padded (the
// water drop at frame 90, one thread, minimum of 3,000).
//
// The padded sums are the CSR sums, in the same order, plus exact zeros, so a product is the
// same bit for bit (up to the sign of an exact zero).

#include <algorithm>
#include <cstddef>
#include <type_traits>
#include <vector>

#include "core/parallel.h"
#include "solvers/linear_solver.h"

namespace tide {

struct PaddedRows {
  static constexpr int kMaxWidth = 8;
  int width = 0;               // entries per row; 0: a row is wider than kMaxWidth (not padded)
  std::vector<double> value;   // rows x width, row-major
  std::vector<int> column;
};

inline PaddedRows pad_rows(const SparseMatrix& a) {
  PaddedRows m;
  const int* outer = a.outerIndexPtr();
  const int* inner = a.innerIndexPtr();
  const double* value = a.valuePtr();
  const std::size_t n = static_cast<std::size_t>(a.rows());
  int width = 0;
  for (std::size_t i = 0; i < n; ++i) width = std::max(width, outer[i + 1] - outer[i]);
  if (width > PaddedRows::kMaxWidth) return m;
  m.width = width;
  m.value.resize(n * width);
  m.column.resize(n * width);
  parallel_for(n, [&](std::size_t i) {
    std::size_t slot = i * width;
    for (int k = outer[i]; k < outer[i + 1]; ++k, ++slot) {
      m.value[slot] = value[k];
      m.column[slot] = inner[k];
    }
    for (; slot < (i + 1) * width; ++slot) {
      m.value[slot] = 0.0;
      m.column[slot] = static_cast<int>(i);
    }
  }, 2048);
  return m;
}

// Calls fn(std::integral_constant<int, W>{}) with W = m.width (0 for an unpadded matrix), so
// that the rows' loop has a width known at compile time.
template <class Fn>
decltype(auto) with_row_width(const PaddedRows& m, Fn&& fn) {
  switch (m.width) {
    case 1: return fn(std::integral_constant<int, 1>{});
    case 2: return fn(std::integral_constant<int, 2>{});
    case 3: return fn(std::integral_constant<int, 3>{});
    case 4: return fn(std::integral_constant<int, 4>{});
    case 5: return fn(std::integral_constant<int, 5>{});
    case 6: return fn(std::integral_constant<int, 6>{});
    case 7: return fn(std::integral_constant<int, 7>{});
    case 8: return fn(std::integral_constant<int, 8>{});
    default: return fn(std::integral_constant<int, 0>{});
  }
}

// Row i of A times x: through the padded rows of width W, or the CSR rows for W = 0.
template <int W>
inline double row_times(const SparseMatrix& a, const PaddedRows& m, std::size_t i,
                        const double* x) {
  double s = 0.0;
  if constexpr (W == 0) {
    const int* outer = a.outerIndexPtr();
    const int* inner = a.innerIndexPtr();
    const double* value = a.valuePtr();
    for (int k = outer[i]; k < outer[i + 1]; ++k) s += value[k] * x[inner[k]];
  } else {
    const double* v = m.value.data() + W * i;
    const int* c = m.column.data() + W * i;
#pragma GCC unroll 8
    for (int k = 0; k < W; ++k) s += v[k] * x[c[k]];
  }
  return s;
}

}  // namespace tide
