#include "core/point_hash_grid.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <stdexcept>
#include <vector>

namespace tide {
namespace {

std::vector<Vec2> random_points(int n, double lo, double hi, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> coord(lo, hi);
  std::vector<Vec2> points(n);
  for (Vec2& p : points) p = Vec2(coord(rng), coord(rng));
  return points;
}

std::vector<Index> brute_force_within(const std::vector<Vec2>& points, const Vec2& x, double r) {
  std::vector<Index> result;
  for (Index i = 0; i < static_cast<Index>(points.size()); ++i) {
    if ((points[i] - x).squaredNorm() <= r * r) result.push_back(i);
  }
  return result;
}

void expect_matches_brute_force(const PointHashGrid& grid, const std::vector<Vec2>& points,
                                const std::vector<Vec2>& queries, double radius) {
  for (const Vec2& x : queries) {
    std::vector<Index> found = grid.within(x, radius);
    std::sort(found.begin(), found.end());
    // Sorted equality also proves no index is reported twice (colliding cells).
    ASSERT_EQ(found, brute_force_within(points, x, radius))
        << "query " << x.transpose() << " radius " << radius;
  }
}

TEST(PointHashGrid, FindsExactlyTheBruteForceNeighboursForSeveralRadiiAndTableSizes) {
  const double bucket_size = 0.4;
  // Negative and positive coordinates, several buckets wide.
  const std::vector<Vec2> points = random_points(3000, -2.3, 1.9, 11);
  std::vector<Vec2> queries = random_points(300, -2.6, 2.2, 12);
  // Queries on bucket boundaries and at the points themselves.
  for (double v : {-0.8, -0.4, 0.0, 0.4, 0.2, -0.2}) {
    queries.emplace_back(v, v);
    queries.emplace_back(v, 0.37);
  }
  for (int k = 0; k < 50; ++k) queries.push_back(points[k * 37]);

  const std::vector<double> radii = {0.0, 0.03, 0.11, 0.2};  // 0.2 = bucket_size / 2
  std::vector<std::vector<std::vector<Index>>> expected(radii.size());
  std::size_t total_expected = 0;
  for (std::size_t r = 0; r < radii.size(); ++r) {
    for (const Vec2& x : queries) {
      expected[r].push_back(brute_force_within(points, x, radii[r]));
      total_expected += expected[r].back().size();
    }
  }
  EXPECT_GT(total_expected, 2000u);  // the comparison is not vacuous

  // table_size 1 and 3 force every cell (or many) into one bucket; 4096 is nearly collision free.
  for (Index table_size : {1, 3, 17, 4096}) {
    PointHashGrid grid(bucket_size, table_size);
    grid.build(points);
    for (std::size_t r = 0; r < radii.size(); ++r) {
      for (std::size_t q = 0; q < queries.size(); ++q) {
        std::vector<Index> found = grid.within(queries[q], radii[r]);
        std::sort(found.begin(), found.end());
        // Sorted equality also proves no index is reported twice (colliding cells).
        ASSERT_EQ(found, expected[r][q]) << "table size " << table_size << ", query "
                                         << queries[q].transpose() << ", radius " << radii[r];
      }
    }
  }
}

TEST(PointHashGrid, FindsNeighboursAcrossTheOriginAndFarFromIt) {
  // Points clustered around cell corners where floor() changes sign, and far away (large
  // cell indices exercise the hash of big and negative integers).
  std::vector<Vec2> points;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> jitter(-0.3, 0.3);
  for (const Vec2& centre : {Vec2(0.0, 0.0), Vec2(-1.0, 1.0), Vec2(1e6, -1e6), Vec2(-5e7, -3e7)}) {
    for (int k = 0; k < 500; ++k) points.push_back(centre + Vec2(jitter(rng), jitter(rng)));
  }
  std::vector<Vec2> queries;
  for (int k = 0; k < 400; ++k) queries.push_back(points[k * 5] + Vec2(jitter(rng), jitter(rng)));
  PointHashGrid grid(0.25, 64);
  grid.build(points);
  expect_matches_brute_force(grid, points, queries, 0.125);
  expect_matches_brute_force(grid, points, queries, 0.05);
}

TEST(PointHashGrid, IncludesPointsExactlyAtTheRadius) {
  const std::vector<Vec2> points = {{0.5, 0.0}, {0.0, -0.5}, {0.5000001, 0.0}, {0.3, 0.4}};
  PointHashGrid grid(1.0, 8);
  grid.build(points);
  std::vector<Index> found = grid.within(Vec2::Zero(), 0.5);
  std::sort(found.begin(), found.end());
  EXPECT_EQ(found, (std::vector<Index>{0, 1, 3}));
}

TEST(PointHashGrid, WithinListsIndicesInTheOrderForEachWithinVisitsThem) {
  const std::vector<Vec2> points = random_points(2000, -1.0, 1.0, 21);
  PointHashGrid grid(0.2, 5);
  grid.build(points);
  for (const Vec2& x : random_points(50, -1.0, 1.0, 22)) {
    std::vector<Index> visited;
    grid.for_each_within(x, 0.1, [&](Index i) { visited.push_back(i); });
    EXPECT_EQ(grid.within(x, 0.1), visited);
  }
}

TEST(PointHashGrid, ListsIndicesInIncreasingOrderWithinABucket) {
  // Every point in one bucket (table size 1): the visit order is the index order.
  const std::vector<Vec2> points = random_points(500, -0.5, 0.5, 31);
  PointHashGrid grid(1.0, 1);
  grid.build(points);
  const std::vector<Index> found = grid.within({0.1, -0.1}, 0.5);
  EXPECT_FALSE(found.empty());
  EXPECT_TRUE(std::is_sorted(found.begin(), found.end()));
}

TEST(PointHashGrid, IsDeterministicAcrossInstancesAndRebuilds) {
  const std::vector<Vec2> points = random_points(1500, -3.0, 3.0, 41);
  PointHashGrid a(0.5, 97);
  PointHashGrid b(0.5, 97);
  a.build(points);
  b.build(points);
  b.build(points);
  for (const Vec2& x : random_points(100, -3.0, 3.0, 42))
    EXPECT_EQ(a.within(x, 0.25), b.within(x, 0.25));
}

TEST(PointHashGrid, RebuildReplacesThePreviousPoints) {
  PointHashGrid grid(1.0, 16);
  grid.build(std::vector<Vec2>{{0.0, 0.0}, {0.1, 0.0}});
  EXPECT_EQ(grid.within({0.0, 0.0}, 0.5).size(), 2u);
  grid.build(std::vector<Vec2>{{5.0, 5.0}});
  EXPECT_TRUE(grid.within({0.0, 0.0}, 0.5).empty());
  EXPECT_EQ(grid.within({5.1, 5.0}, 0.5), (std::vector<Index>{0}));
  grid.build(std::vector<Vec2>{});
  EXPECT_TRUE(grid.within({5.1, 5.0}, 0.5).empty());
}

TEST(PointHashGrid, FindsNothingBeforeTheFirstBuild) {
  PointHashGrid grid(1.0, 16);
  EXPECT_TRUE(grid.within({0.0, 0.0}, 0.5).empty());
}

TEST(PointHashGrid, ThrowsForARadiusLargerThanHalfTheBucket) {
  PointHashGrid grid(0.4, 16);
  grid.build(random_points(100, 0.0, 1.0, 51));
  EXPECT_NO_THROW(grid.within({0.5, 0.5}, 0.2));
  EXPECT_NO_THROW(grid.within({0.5, 0.5}, 0.4 / 2.0));
  EXPECT_THROW(grid.within({0.5, 0.5}, 0.2001), std::invalid_argument);
  EXPECT_THROW(grid.within({0.5, 0.5}, 1.0), std::invalid_argument);
  EXPECT_THROW(grid.within({0.5, 0.5}, -0.1), std::invalid_argument);
  EXPECT_THROW(grid.for_each_within({0.5, 0.5}, 0.3, [](Index) {}), std::invalid_argument);
  EXPECT_EQ(grid.bucket_size(), 0.4);
}

TEST(PointHashGrid, RejectsANonPositiveBucketSize) {
  EXPECT_THROW(PointHashGrid(0.0, 16), std::invalid_argument);
  EXPECT_THROW(PointHashGrid(-1.0, 16), std::invalid_argument);
  EXPECT_NO_THROW(PointHashGrid(1.0, 0));  // table size is rounded up to 1
}

}  // namespace
}  // namespace tide
