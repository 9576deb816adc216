// The conformance suite every registered grid type runs (INSTANTIATE over grid_type_names(), so a
// newly registered type is tested automatically). On a type registered as not complete, a test
// that reaches an operation it does not implement yet is reported as skipped, naming the
// operation, and the others run; on a complete type that is a failure.

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <optional>
#include <random>
#include <set>
#include <string>
#include <string_view>

#include "core/error.h"
#include "grids/grid_factory.h"
#include "grids/mac_grid.h"

namespace tide {
namespace {

// The message of the NotImplementedError that body throws (never empty), or nullopt when it
// throws none.
template <class Body>
std::optional<std::string> unimplemented_operation(const Body& body) {
  try {
    body();
  } catch (const NotImplementedError& e) {
    return *e.what() != '\0' ? std::string(e.what()) : "an operation (NotImplementedError)";
  }
  return std::nullopt;
}

// A grid type half done, as a new one is while it is written: a MAC grid whose interpolation
// stencils are not implemented yet. The suite runs on it too (below), so the skip above is
// itself exercised: the tests that need a stencil are skipped, the others pass.
constexpr std::string_view kHalfDone = "half_done";

class HalfDoneGrid final : public Grid {
 public:
  HalfDoneGrid(const Box2& domain, const std::array<Index, 2>& n) : mac_(domain, n[0], n[1]) {}
  std::string_view type_name() const override { return kHalfDone; }
  Index num_cells() const override { return mac_.num_cells(); }
  Index num_faces() const override { return mac_.num_faces(); }
  Index num_nodes() const override { return mac_.num_nodes(); }
  Box2 domain() const override { return mac_.domain(); }
  double min_cell_size() const override { return mac_.min_cell_size(); }
  Vec2 cell_center(CellId c) const override { return mac_.cell_center(c); }
  double cell_volume(CellId c) const override { return mac_.cell_volume(c); }
  CellFaceList cell_faces(CellId c) const override { return mac_.cell_faces(c); }
  CellId locate(const Vec2& x) const override { return mac_.locate(x); }
  Vec2 face_center(FaceId f) const override { return mac_.face_center(f); }
  Axis face_axis(FaceId f) const override { return mac_.face_axis(f); }
  double face_area(FaceId f) const override { return mac_.face_area(f); }
  std::array<CellId, 2> face_cells(FaceId f) const override { return mac_.face_cells(f); }
  std::array<NodeId, 2> face_nodes(FaceId f) const override { return mac_.face_nodes(f); }
  FaceList face_neighbors(FaceId f) const override { return mac_.face_neighbors(f); }
  double face_cell_distance(FaceId f) const override { return mac_.face_cell_distance(f); }
  Vec2 node_position(NodeId n) const override { return mac_.node_position(n); }
  Stencil face_stencil(Axis, const Vec2&) const override { missing("face_stencil"); }
  GradientStencil face_gradient_stencil(Axis, const Vec2&) const override {
    missing("face_gradient_stencil");
  }
  Stencil cell_stencil(const Vec2&) const override { missing("cell_stencil"); }
  Stencil node_stencil(const Vec2&) const override { missing("node_stencil"); }

 private:
  [[noreturn]] static void missing(const char* operation) {
    throw NotImplementedError(std::string("half_done grid: ") + operation +
                              " is not implemented yet");
  }
  MacGrid mac_;
};

class GridConformance : public ::testing::TestWithParam<std::string_view> {
 protected:
  void SetUp() override {
    GridConfig config;
    config.type = std::string(GetParam());
    config.domain = Box2{Vec2(-0.5, 0.25), Vec2(1.5, 1.25)};
    config.resolution = {16, 8};
    grid_ = GetParam() == kHalfDone
                ? std::make_unique<HalfDoneGrid>(config.domain, config.resolution)
                : make_grid(config);
  }
  // Runs a test's body. On a type that is not complete yet (grid_type_complete), an operation
  // it does not implement (NotImplementedError) skips the test, naming the operation: a type
  // can be filled in one operation at a time and the suite shows what is left. On a complete
  // type the same is a failure.
  template <class Body>
  void conform(const Body& body) {
    const std::optional<std::string> missing = unimplemented_operation(body);
    if (!missing) return;
    if (grid_type_complete(GetParam()))
      ADD_FAILURE() << GetParam() << " is registered as complete, but: " << *missing;
    else
      GTEST_SKIP() << *missing;
  }
  std::vector<Vec2> random_points(int n, double inset) const {
    std::mt19937 rng(7);
    const Box2 b = grid_->domain();
    std::uniform_real_distribution<double> ux(b.min.x() + inset, b.max.x() - inset);
    std::uniform_real_distribution<double> uy(b.min.y() + inset, b.max.y() - inset);
    std::vector<Vec2> pts;
    for (int i = 0; i < n; ++i) pts.emplace_back(ux(rng), uy(rng));
    return pts;
  }
  std::unique_ptr<Grid> grid_;
};

TEST_P(GridConformance, LocateOfCellCenterIsTheCell) {
  conform([&] {
    for (CellId c = 0; c < grid_->num_cells(); ++c) EXPECT_EQ(grid_->locate(grid_->cell_center(c)), c);
  });
}

TEST_P(GridConformance, CellVolumesTileTheDomain) {
  conform([&] {
    double total = 0.0;
    for (CellId c = 0; c < grid_->num_cells(); ++c) total += grid_->cell_volume(c);
    const Vec2 size = grid_->domain().size();
    EXPECT_NEAR(total, size.x() * size.y(), 1e-12);
  });
}

TEST_P(GridConformance, FaceCellsAndCellFacesAgree) {
  conform([&] {
    for (CellId c = 0; c < grid_->num_cells(); ++c) {
      for (const CellFace& cf : grid_->cell_faces(c)) {
        const auto cells = grid_->face_cells(cf.face);
        // sign +1: the face normal (+axis) points out of c, so c is on the minus side.
        EXPECT_EQ(cells[cf.sign > 0 ? 0 : 1], c);
        EXPECT_EQ(cells[cf.sign > 0 ? 1 : 0], cf.neighbor);
      }
    }
    for (FaceId f = 0; f < grid_->num_faces(); ++f) {
      const auto cells = grid_->face_cells(f);
      EXPECT_FALSE(cells[0] == kNoCell && cells[1] == kNoCell);
      const Vec2 x = grid_->face_center(f);
      const int a = axis_index(grid_->face_axis(f));
      if (cells[0] != kNoCell) {
        EXPECT_LT(grid_->cell_center(cells[0])[a], x[a]);
      }
      if (cells[1] != kNoCell) {
        EXPECT_GT(grid_->cell_center(cells[1])[a], x[a]);
      }
      if (cells[0] != kNoCell && cells[1] != kNoCell) {
        EXPECT_NEAR((grid_->cell_center(cells[1]) - grid_->cell_center(cells[0])).norm(),
                    grid_->face_cell_distance(f), 1e-12);
      }
    }
  });
}

TEST_P(GridConformance, DivergenceOfConstantFieldIsZeroAndOfIdentityIsTwo) {
  conform([&] {
    // u = (a, b) constant and u = (x, y): flux divergence per cell is 0 and 2 exactly.
    FaceField constant(grid_->num_faces()), identity(grid_->num_faces());
    for (FaceId f = 0; f < grid_->num_faces(); ++f) {
      const int a = axis_index(grid_->face_axis(f));
      constant[f] = a == 0 ? 0.7 : -1.3;
      identity[f] = grid_->face_center(f)[a];
    }
    for (CellId c = 0; c < grid_->num_cells(); ++c) {
      double d0 = 0.0, d1 = 0.0;
      for (const CellFace& cf : grid_->cell_faces(c)) {
        d0 += cf.sign * constant[cf.face] * grid_->face_area(cf.face);
        d1 += cf.sign * identity[cf.face] * grid_->face_area(cf.face);
      }
      EXPECT_NEAR(d0 / grid_->cell_volume(c), 0.0, 1e-12);
      EXPECT_NEAR(d1 / grid_->cell_volume(c), 2.0, 1e-10);
    }
  });
}

TEST_P(GridConformance, FaceStencilReproducesLinearFieldsInside) {
  conform([&] {
    auto field = [](const Vec2& x, int a) { return a == 0 ? 0.3 + 2.0 * x.x() - 1.5 * x.y()
                                                          : -0.2 + 0.5 * x.x() + 3.0 * x.y(); };
    FaceField u(grid_->num_faces());
    for (FaceId f = 0; f < grid_->num_faces(); ++f)
      u[f] = field(grid_->face_center(f), axis_index(grid_->face_axis(f)));
    // Inside the hull of the samples of both components: half a cell from the walls.
    for (const Vec2& x : random_points(500, 0.5 * grid_->min_cell_size() + 1e-9)) {
      for (int a = 0; a < 2; ++a) {
        const Stencil s = grid_->face_stencil(static_cast<Axis>(a), x);
        double wsum = 0.0;
        for (int k = 0; k < s.count; ++k) {
          wsum += s.weight[k];
          EXPECT_EQ(axis_index(grid_->face_axis(s.id[k])), a);
        }
        EXPECT_NEAR(wsum, 1.0, 1e-12);
        EXPECT_NEAR(s.apply(u), field(x, a), 1e-12);
      }
    }
  });
}

TEST_P(GridConformance, FaceGradientStencilGivesExactGradientsOfLinearFieldsAndTrueOffsets) {
  conform([&] {
    // What APIC relies on: the same ids and weights as face_stencil; sum_k gradient[k] u[id[k]]
    // is the exact (constant) gradient of a linear field; offsets are face_center(id) - x; and,
    // inside the sample hull, the two identities sum_k w_k offset_k = 0 and
    // grad(w_k) D = w_k offset_k with D = sum_k w_k offset_k offset_k^T (all to 1e-12 relative).
    const Vec2 grad[2] = {Vec2(2.0, -1.5), Vec2(0.5, 3.0)};
    auto field = [&](const Vec2& x, int a) { return (a == 0 ? 0.3 : -0.2) + grad[a].dot(x); };
    FaceField u(grid_->num_faces());
    for (FaceId f = 0; f < grid_->num_faces(); ++f)
      u[f] = field(grid_->face_center(f), axis_index(grid_->face_axis(f)));
    const double h = grid_->min_cell_size();
    for (const Vec2& x : random_points(500, 0.5 * h + 1e-9)) {
      for (int a = 0; a < 2; ++a) {
        const Stencil plain = grid_->face_stencil(static_cast<Axis>(a), x);
        const GradientStencil g = grid_->face_gradient_stencil(static_cast<Axis>(a), x);
        ASSERT_EQ(g.stencil.count, plain.count);
        Vec2 gradient = Vec2::Zero(), first_moment = Vec2::Zero();
        Mat2 d = Mat2::Zero();
        for (int k = 0; k < g.stencil.count; ++k) {
          EXPECT_EQ(g.stencil.id[k], plain.id[k]);
          EXPECT_EQ(g.stencil.weight[k], plain.weight[k]);
          const Vec2 want_offset = grid_->face_center(g.stencil.id[k]) - x;
          EXPECT_NEAR((g.offset[k] - want_offset).norm(), 0.0, 1e-12);
          gradient += g.gradient[k] * u[g.stencil.id[k]];
          first_moment += g.stencil.weight[k] * g.offset[k];
          d += g.stencil.weight[k] * g.offset[k] * g.offset[k].transpose();
        }
        EXPECT_NEAR((gradient - grad[a]).norm(), 0.0, 1e-12);
        EXPECT_NEAR(first_moment.norm(), 0.0, 1e-12);
        for (int k = 0; k < g.stencil.count; ++k)
          EXPECT_NEAR((d * g.gradient[k] - g.stencil.weight[k] * g.offset[k]).norm(), 0.0,
                      1e-12 * h);
      }
    }
  });
}

TEST_P(GridConformance, CellAndNodeStencilsReproduceLinearFields) {
  conform([&] {
    auto field = [](const Vec2& x) { return 1.0 - 0.25 * x.x() + 4.0 * x.y(); };
    CellField cells(grid_->num_cells());
    for (CellId c = 0; c < grid_->num_cells(); ++c) cells[c] = field(grid_->cell_center(c));
    NodeField nodes(grid_->num_nodes());
    for (NodeId n = 0; n < grid_->num_nodes(); ++n) nodes[n] = field(grid_->node_position(n));
    for (const Vec2& x : random_points(500, 0.5 * grid_->min_cell_size() + 1e-9)) {
      EXPECT_NEAR(grid_->cell_stencil(x).apply(cells), field(x), 1e-12);
      EXPECT_NEAR(grid_->node_stencil(x).apply(nodes), field(x), 1e-12);
    }
  });
}

TEST_P(GridConformance, FaceNodesAreTheFaceEnds) {
  conform([&] {
    for (FaceId f = 0; f < grid_->num_faces(); ++f) {
      const auto ends = grid_->face_nodes(f);
      const Vec2 a = grid_->node_position(ends[0]), b = grid_->node_position(ends[1]);
      EXPECT_NEAR(((a + b) / 2 - grid_->face_center(f)).norm(), 0.0, 1e-12);
      EXPECT_NEAR((b - a).norm(), grid_->face_area(f), 1e-12);
      // The segment is perpendicular to the face normal.
      EXPECT_NEAR((b - a)[axis_index(grid_->face_axis(f))], 0.0, 1e-12);
    }
  });
}

TEST_P(GridConformance, FaceNeighborsShareTheAxisAndAreSymmetric) {
  conform([&] {
    for (FaceId f = 0; f < grid_->num_faces(); ++f) {
      for (FaceId n : grid_->face_neighbors(f)) {
        EXPECT_EQ(grid_->face_axis(n), grid_->face_axis(f));
        const auto back = grid_->face_neighbors(n);
        EXPECT_NE(std::find(back.begin(), back.end(), f), back.end());
      }
    }
  });
}

TEST_P(GridConformance, LocateClampsPointsOutsideTheDomain) {
  conform([&] {
    const Box2 b = grid_->domain();
    const CellId c = grid_->locate(b.min - Vec2(10.0, 10.0));
    ASSERT_GE(c, 0);
    ASSERT_LT(c, grid_->num_cells());
    EXPECT_EQ(c, grid_->locate(b.min + Vec2(1e-9, 1e-9)));
  });
}

INSTANTIATE_TEST_SUITE_P(AllGrids, GridConformance, ::testing::ValuesIn(grid_type_names()),
                         [](const auto& info) { return std::string(info.param); });
INSTANTIATE_TEST_SUITE_P(AHalfDoneGrid, GridConformance, ::testing::Values(kHalfDone),
                         [](const auto& info) { return std::string(info.param); });

TEST(GridConformanceSkip, NamesTheOperationAGridDoesNotImplementYet) {
  const HalfDoneGrid grid(Box2{Vec2(0.0, 0.0), Vec2(1.0, 1.0)}, {4, 4});
  EXPECT_EQ(unimplemented_operation([&] { (void)grid.num_cells(); }), std::nullopt);
  EXPECT_EQ(unimplemented_operation([&] { (void)grid.cell_stencil(Vec2(0.5, 0.5)); }),
            "half_done grid: cell_stencil is not implemented yet");
  EXPECT_EQ(unimplemented_operation([] { throw NotImplementedError(""); }),
            "an operation (NotImplementedError)");
  // Other errors are not a skip: they reach the test, which fails.
  EXPECT_THROW((void)unimplemented_operation([] { throw InputError("bad"); }), InputError);
  // Only a type that is not complete may skip: the MAC grid may not.
  EXPECT_TRUE(grid_type_complete("mac"));
  EXPECT_FALSE(grid_type_complete("quadtree"));
  EXPECT_FALSE(grid_type_complete(kHalfDone));
}

TEST(QuadtreeGrid, UnimplementedOperationsThrowNotImplemented) {
  GridConfig config;
  config.type = "quadtree";
  const auto grid = make_grid(config);
  EXPECT_EQ(grid->type_name(), "quadtree");
  try {
    (void)grid->num_cells();
    FAIL() << "expected NotImplementedError";
  } catch (const NotImplementedError& e) {
    EXPECT_NE(std::string(e.what()).find("not implemented yet"), std::string::npos);
  }
  EXPECT_THROW((void)grid->face_stencil(Axis::kX, Vec2(0.5, 0.5)), NotImplementedError);
  EXPECT_THROW((void)grid->face_gradient_stencil(Axis::kX, Vec2(0.5, 0.5)), NotImplementedError);
}

TEST(GridFactory, UnknownTypeListsTheKnownOnes) {
  GridConfig config;
  config.type = "hexagonal";
  try {
    (void)make_grid(config);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("mac"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("quadtree"), std::string::npos);
  }
}

}  // namespace
}  // namespace tide
