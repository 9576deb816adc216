#pragma once
// Builds a row-major sparse matrix row by row, straight into CSR arrays (no triplets, no
// insertion): the assembly of the pressure and viscosity systems, whose rows come in order and
// have at most a handful of entries each.

#include <algorithm>
#include <array>
#include <utility>
#include <vector>

#include "core/parallel.h"
#include "solvers/linear_solver.h"

namespace tide {

class CsrBuilder {
 public:
  static constexpr int kMaxRowEntries = 9;  // up to 8 neighbours and the diagonal

  explicit CsrBuilder(Index rows) : rows_(rows) {
    outer_.reserve(rows + 1);
    outer_.push_back(0);
    inner_.reserve(5 * static_cast<std::size_t>(rows));
    value_.reserve(5 * static_cast<std::size_t>(rows));
  }

  using RowEntries = std::array<std::pair<Index, double>, kMaxRowEntries>;

  // Sorts a row's entries by column: an insertion sort, as a row has at most kMaxRowEntries
  // (usually five, in a grid's order that is nearly sorted already); std::sort's set-up cost
  // was most of the pressure matrix's assembly at the seed's sizes.
  static void sort_row(RowEntries& entries, int count) {
    for (int a = 1; a < count; ++a) {
      const std::pair<Index, double> entry = entries[a];
      int b = a;
      for (; b > 0 && entries[b - 1].first > entry.first; --b) entries[b] = entries[b - 1];
      entries[b] = entry;
    }
  }

  // Appends the next row: its entries in any order (columns distinct).
  void add_row(RowEntries& entries, int count) {
    sort_row(entries, count);
    for (int e = 0; e < count; ++e) {
      inner_.push_back(entries[e].first);
      value_.push_back(entries[e].second);
    }
    outer_.push_back(static_cast<int>(inner_.size()));
  }

  // The rows x rows matrix; call once, after every row was added.
  SparseMatrix finish() const {
    SparseMatrix m(rows_, rows_);
    m.resizeNonZeros(static_cast<Index>(inner_.size()));
    std::copy(outer_.begin(), outer_.end(), m.outerIndexPtr());
    std::copy(inner_.begin(), inner_.end(), m.innerIndexPtr());
    std::copy(value_.begin(), value_.end(), m.valuePtr());
    return m;
  }

 private:
  Index rows_;
  std::vector<int> outer_;
  std::vector<int> inner_;
  std::vector<double> value_;
};

// The same matrix built in parallel, into m: row(r, entries) fills row r's entries (any order,
// columns distinct) and returns their count. Each row is computed once into a scratch slot and
// packed after the counts are summed; rows are independent, so the result does not depend on
// the thread count. (Into an argument: Eigen 3.4's SparseMatrix has no move assignment, and a
// returned matrix would be copied.)
template <class RowFn>
void build_csr_parallel(Index rows, RowFn&& row, SparseMatrix& m) {
  // Kept between calls (per calling thread): a system is assembled every substep.
  thread_local std::vector<CsrBuilder::RowEntries> scratch;
  thread_local std::vector<int> outer;
  if (scratch.size() < static_cast<std::size_t>(rows)) scratch.resize(rows);
  outer.assign(static_cast<std::size_t>(rows) + 1, 0);
  CsrBuilder::RowEntries* slots = scratch.data();
  int* counts = outer.data();
  parallel_for(static_cast<std::size_t>(rows), [&](std::size_t r) {
    const int count = row(static_cast<Index>(r), slots[r]);
    CsrBuilder::sort_row(slots[r], count);
    counts[r + 1] = count;
  }, 1024);
  for (Index r = 0; r < rows; ++r) counts[r + 1] += counts[r];
  m.resize(rows, rows);
  m.resizeNonZeros(counts[rows]);
  std::copy(counts, counts + rows + 1, m.outerIndexPtr());
  int* inner = m.innerIndexPtr();
  double* value = m.valuePtr();
  parallel_for(static_cast<std::size_t>(rows), [&](std::size_t r) {
    for (int e = 0, begin = counts[r], count = counts[r + 1] - begin; e < count; ++e) {
      inner[begin + e] = slots[r][e].first;
      value[begin + e] = slots[r][e].second;
    }
  }, 2048);
}

}  // namespace tide
