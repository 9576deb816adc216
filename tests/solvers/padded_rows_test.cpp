// Padded rows (solvers/padded_rows.h): against the CSR rows they come from.
// - Known answer: on random matrices whose rows have 0 to 6 entries, every row product through
//   the padded rows equals the CSR product bit for bit (the same sums in the same order, plus
//   exact zeros), and the padding sits on the row's own column with value 0.
// - A row wider than kMaxWidth leaves the matrix unpadded (width 0), and the CSR path serves.

#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "solvers/padded_rows.h"

namespace tide {
namespace {

SparseMatrix random_rows(int n, int max_entries, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> count(0, max_entries), column(0, n - 1);
  std::uniform_real_distribution<double> value(-2.0, 2.0);
  std::vector<Eigen::Triplet<double>> entries;
  for (int i = 0; i < n; ++i) {
    const int m = count(rng);
    for (int k = 0; k < m; ++k) entries.emplace_back(i, column(rng), value(rng));
  }
  SparseMatrix a(n, n);
  a.setFromTriplets(entries.begin(), entries.end());  // duplicates summed, columns sorted
  a.makeCompressed();
  return a;
}

template <int W>
void expect_same_products(const SparseMatrix& a, const PaddedRows& rows,
                          const Eigen::VectorXd& x) {
  const PaddedRows csr;  // width 0
  for (Index i = 0; i < a.rows(); ++i)
    ASSERT_EQ(row_times<W>(a, rows, i, x.data()), row_times<0>(a, csr, i, x.data()))
        << "row " << i;
}

TEST(PaddedRows, ProductsEqualTheCsrProductsBitForBit) {
  for (std::uint32_t seed : {1u, 2u, 3u}) {
    const SparseMatrix a = random_rows(500, 6, seed);
    const PaddedRows rows = pad_rows(a);
    int widest = 0;
    for (Index i = 0; i < a.rows(); ++i)
      widest = std::max(widest, a.outerIndexPtr()[i + 1] - a.outerIndexPtr()[i]);
    ASSERT_EQ(rows.width, widest);
    ASSERT_GT(rows.width, 0);
    for (Index i = 0; i < a.rows(); ++i) {
      const int entries = a.outerIndexPtr()[i + 1] - a.outerIndexPtr()[i];
      for (int k = entries; k < rows.width; ++k) {
        EXPECT_EQ(rows.value[i * rows.width + k], 0.0);
        EXPECT_EQ(rows.column[i * rows.width + k], i);
      }
    }
    std::mt19937 rng(seed + 10);
    std::uniform_real_distribution<double> value(-1.0, 1.0);
    Eigen::VectorXd x(a.rows());
    for (Index i = 0; i < x.size(); ++i) x[i] = value(rng);
    with_row_width(rows, [&](auto width) {
      constexpr int W = decltype(width)::value;
      ASSERT_EQ(W, rows.width);
      expect_same_products<W>(a, rows, x);
    });
  }
}

TEST(PaddedRows, ARowWiderThanTheLimitLeavesTheMatrixInCsr) {
  const SparseMatrix a = random_rows(300, 40, 7);  // rows of up to 40 entries
  const PaddedRows rows = pad_rows(a);
  EXPECT_EQ(rows.width, 0);
  EXPECT_TRUE(rows.value.empty());
  with_row_width(rows, [&](auto width) { EXPECT_EQ(decltype(width)::value, 0); });
}

}  // namespace
}  // namespace tide
