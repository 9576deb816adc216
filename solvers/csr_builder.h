#pragma once
// Builds a row-major sparse matrix row by row, straight into CSR arrays (no triplets, no
// insertion): the assembly of the pressure and viscosity systems, whose rows come in order and
// have at most a handful of entries each.

#include <algorithm>
#include <array>
#include <utility>
#include <vector>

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

  // Appends the next row: its entries in any order (columns distinct).
  void add_row(std::array<std::pair<Index, double>, kMaxRowEntries>& entries, int count) {
    std::sort(entries.begin(), entries.begin() + count,
              [](const auto& a, const auto& b) { return a.first < b.first; });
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

}  // namespace tide
