// The active region (grids/active_region.h) against brute force: on random sets of occupied
// cells, every cell within `rings` cells of one is in it, each row's cells are one span whose
// ends are such cells, and its faces are exactly the faces of its cells, all in increasing id.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <random>
#include <set>
#include <vector>

#include "grids/active_region.h"
#include "grids/mac_grid.h"
#include "grids/quadtree_grid.h"

namespace tide {
namespace {

// Whether cell (i, j) is within `rings` cells, along each axis, of an occupied cell.
bool near_occupied(const MacGrid& g, const std::set<CellId>& occupied, Index i, Index j,
                   int rings) {
  for (CellId c : occupied)
    if (std::abs(c % g.nx() - i) <= rings && std::abs(c / g.nx() - j) <= rings) return true;
  return false;
}

void expect_region_matches_brute_force(const MacGrid& g, const std::set<CellId>& occupied,
                                       int rings) {
  const std::vector<CellId> list(occupied.begin(), occupied.end());
  ActiveRegion region;
  ASSERT_TRUE(build_active_region(g, list, rings, region));
  ASSERT_TRUE(std::is_sorted(region.cells.begin(), region.cells.end()));
  ASSERT_TRUE(std::adjacent_find(region.cells.begin(), region.cells.end()) == region.cells.end());
  const std::set<CellId> cells(region.cells.begin(), region.cells.end());
  for (Index j = 0; j < g.ny(); ++j) {
    // The row's near cells, and the span the region holds for it.
    Index lo = g.nx(), hi = -1;
    for (Index i = 0; i < g.nx(); ++i)
      if (near_occupied(g, occupied, i, j, rings)) lo = std::min(lo, i), hi = std::max(hi, i);
    for (Index i = 0; i < g.nx(); ++i)
      EXPECT_EQ(cells.count(g.cell(i, j)) == 1, i >= lo && i <= hi)
          << "cell (" << i << ", " << j << "), rings " << rings;
  }
  std::set<FaceId> faces;
  for (CellId c : region.cells)
    for (const CellFace& cf : g.cell_faces(c)) faces.insert(cf.face);
  EXPECT_EQ(region.faces, std::vector<FaceId>(faces.begin(), faces.end())) << "rings " << rings;
}

TEST(ActiveRegion, HoldsTheCellsNearTheOccupiedOnesAsOneSpanPerRowAndExactlyTheirFaces) {
  const MacGrid g(Box2(Vec2(0.0, 0.0), Vec2(3.7, 2.3)), 37, 23);
  std::mt19937 random(7);
  for (int trial = 0; trial < 12; ++trial) {
    std::set<CellId> occupied;
    const int count = 1 + trial * 3;
    std::uniform_int_distribution<CellId> any_cell(0, g.num_cells() - 1);
    for (int k = 0; k < count; ++k) occupied.insert(any_cell(random));
    for (int rings : {0, 1, 2, 5}) expect_region_matches_brute_force(g, occupied, rings);
  }
  // Two blobs in the same rows (the double dam break): the gap between them is in the span.
  expect_region_matches_brute_force(g, {g.cell(1, 3), g.cell(35, 3)}, 1);
  // Rings reaching past every edge.
  expect_region_matches_brute_force(g, {g.cell(0, 0), g.cell(36, 22)}, 40);
}

TEST(ActiveRegion, IsEmptyWithoutOccupiedCells) {
  const MacGrid g(Box2(Vec2(0.0, 0.0), Vec2(1.0, 1.0)), 8, 8);
  ActiveRegion region;
  region.cells = {1, 2};
  region.faces = {3};
  ASSERT_TRUE(build_active_region(g, {}, 3, region));
  EXPECT_TRUE(region.cells.empty());
  EXPECT_TRUE(region.faces.empty());
}

// A grid type without the lattice gets no region: its stages work on the whole grid.
TEST(ActiveRegion, IsNotBuiltOnOtherGridTypes) {
  const QuadtreeGrid q(Box2(Vec2(0.0, 0.0), Vec2(1.0, 1.0)), 8, 8);
  ActiveRegion region;
  region.cells = {1};
  EXPECT_FALSE(build_active_region(q, std::vector<CellId>{0}, 2, region));
  EXPECT_TRUE(region.cells.empty());
}

TEST(ActiveRegion, FillsTouchOnlyTheRegionAndSizeAFieldOfAnotherSizeWhole) {
  const MacGrid g(Box2(Vec2(0.0, 0.0), Vec2(1.0, 1.0)), 10, 6);
  const std::vector<CellId> occupied = {g.cell(4, 2)};
  ActiveRegion region;
  ASSERT_TRUE(build_active_region(g, occupied, 1, region));
  CellField cells = CellField::Constant(g.num_cells(), 7.0);
  fill_cells(g, &region, cells, -1.0);
  for (CellId c = 0; c < g.num_cells(); ++c)
    EXPECT_EQ(cells[c],
              std::binary_search(region.cells.begin(), region.cells.end(), c) ? -1.0 : 7.0);
  std::vector<std::uint8_t> valid(static_cast<std::size_t>(g.num_faces()), 1);
  fill_faces(g, &region, valid, std::uint8_t{0});
  for (FaceId f = 0; f < g.num_faces(); ++f)
    EXPECT_EQ(valid[f], std::binary_search(region.faces.begin(), region.faces.end(), f) ? 0 : 1);
  // No region, or a field not sized to the grid: the whole field, sized.
  FaceField faces;
  fill_faces(g, &region, faces, 2.5);
  EXPECT_EQ(faces.size(), g.num_faces());
  EXPECT_TRUE((faces.array() == 2.5).all());
  fill_cells(g, nullptr, cells, 0.0);
  EXPECT_TRUE((cells.array() == 0.0).all());
  // Collected in increasing id, from the region's cells only.
  const std::vector<CellId> even = collect_cells(g, &region, [](CellId c) { return c % 2 == 0; });
  std::vector<CellId> expected;
  for (CellId c : region.cells)
    if (c % 2 == 0) expected.push_back(c);
  EXPECT_EQ(even, expected);
  EXPECT_EQ(collect_faces(g, nullptr, [](FaceId) { return true; }).size(),
            static_cast<std::size_t>(g.num_faces()));
}

}  // namespace
}  // namespace tide
