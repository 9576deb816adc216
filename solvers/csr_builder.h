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

  // Sorts a row's entries by column.
  static void sort_row(RowEntries& entries, int count) {
    std::sort(entries.begin(), entries.begin() + count,
              [](const auto& a, const auto& b) { return a.first < b.first; });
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

// The same matrix built in parallel: row(r, entries) fills row r's entries (any order, columns
// distinct) and returns their count. It is called twice per row (to count, then to fill), so it
// must give the same answer both times; rows are independent, so the result does not depend
// on the thread count.
template <class RowFn>
SparseMatrix build_csr_parallel(Index rows, RowFn&& row) {
  std::vector<int> outer(static_cast<std::size_t>(rows) + 1, 0);
  parallel_for(static_cast<std::size_t>(rows), [&](std::size_t r) {
    CsrBuilder::RowEntries entries;
    outer[r + 1] = row(static_cast<Index>(r), entries);
  }, 2048);
  for (Index r = 0; r < rows; ++r) outer[r + 1] += outer[r];
  SparseMatrix m(rows, rows);
  m.resizeNonZeros(outer[rows]);
  std::copy(outer.begin(), outer.end(), m.outerIndexPtr());
  int* inner = m.innerIndexPtr();
  double* value = m.valuePtr();
  parallel_for(static_cast<std::size_t>(rows), [&](std::size_t r) {
    CsrBuilder::RowEntries entries;
    const int count = row(static_cast<Index>(r), entries);
    CsrBuilder::sort_row(entries, count);
    for (int e = 0; e < count; ++e) {
      inner[outer[r] + e] = entries[e].first;
      value[outer[r] + e] = entries[e].second;
    }
  }, 2048);
  return m;
}

}  // namespace tide
