#include "grids/mac_grid.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "grids/cell_scalar_field.h"
#include "grids/solid_geometry.h"

namespace tide {
namespace {

TEST(MacGrid, CountsAndIdsFollowTheDocumentedLayout) {
  const MacGrid g(Box2{Vec2(0, 0), Vec2(2, 1)}, 4, 2);
  EXPECT_EQ(g.num_cells(), 8);
  EXPECT_EQ(g.num_x_faces(), 10);
  EXPECT_EQ(g.num_faces(), 10 + 12);
  EXPECT_EQ(g.num_nodes(), 15);
  EXPECT_DOUBLE_EQ(g.min_cell_size(), 0.5);
  EXPECT_EQ(g.face_center(g.x_face(2, 1)), Vec2(1.0, 0.75));
  EXPECT_EQ(g.face_center(g.y_face(1, 2)), Vec2(0.75, 1.0));
  EXPECT_EQ(g.face_cells(g.x_face(0, 0))[0], kNoCell);
  EXPECT_EQ(g.face_cells(g.x_face(0, 0))[1], g.cell(0, 0));
  EXPECT_EQ(g.face_cells(g.y_face(3, 2))[1], kNoCell);
}

TEST(MacGrid, RejectsEmptyResolutionOrDomain) {
  EXPECT_THROW(MacGrid(Box2{Vec2(0, 0), Vec2(1, 1)}, 0, 4), InputError);
  EXPECT_THROW(MacGrid(Box2{Vec2(0, 0), Vec2(0, 1)}, 4, 4), InputError);
}

TEST(MacGrid, StencilOutsideTheSampleHullClampsToTheNearestSamples) {
  const MacGrid g(Box2{Vec2(0, 0), Vec2(1, 1)}, 4, 4);
  FaceField u = FaceField::Zero(g.num_faces());
  for (FaceId f = 0; f < g.num_x_faces(); ++f) u[f] = g.face_center(f).y();
  // Below the first x-face row (y < h/2) the value is the row's: constant extrapolation.
  EXPECT_NEAR(g.face_stencil(Axis::kX, Vec2(0.3, 0.01)).apply(u), 0.125, 1e-15);
  EXPECT_NEAR(g.face_stencil(Axis::kX, Vec2(0.3, 0.99)).apply(u), 0.875, 1e-15);
}

TEST(SolidGeometry, FractionOutsideIsTheLinearZeroCrossing) {
  EXPECT_DOUBLE_EQ(fraction_outside(1.0, 2.0), 1.0);
  EXPECT_DOUBLE_EQ(fraction_outside(-1.0, -2.0), 0.0);
  EXPECT_DOUBLE_EQ(fraction_outside(1.0, -3.0), 0.25);
  EXPECT_DOUBLE_EQ(fraction_outside(-1.0, 1.0), 0.5);
  // A segment lying on the surface is closed; one end on it, the other outside, is open.
  EXPECT_EQ(fraction_outside(0.0, 0.0), 0.0);
  EXPECT_EQ(fraction_outside(0.0, 0.5), 1.0);
  EXPECT_EQ(fraction_outside(0.0, -0.5), 0.0);
}

TEST(SolidGeometry, WallFacesAreClosedAndOpenFacesFarFromSolids) {
  const MacGrid g(Box2{Vec2(0, 0), Vec2(1, 1)}, 8, 8);
  const SolidGeometry s = build_solid_geometry(g, {});
  for (FaceId f = 0; f < g.num_faces(); ++f) {
    const auto cells = g.face_cells(f);
    const bool wall = cells[0] == kNoCell || cells[1] == kNoCell;
    EXPECT_EQ(s.face_fluid_fraction[f], wall ? 0.0 : 1.0);
  }
  EXPECT_EQ(s.wall_faces.size(), 4u * 8u);
  // Near-solid faces: exactly the open faces within one cell of a wall, each with the wall's
  // inward normal.
  std::size_t near = 0;
  for (FaceId f = 0; f < g.num_faces(); ++f) {
    const Vec2 x = g.face_center(f);
    const double d = std::min({x.x(), 1 - x.x(), x.y(), 1 - x.y()});
    near += s.face_fluid_fraction[f] > 0.0 && d < 0.125;
  }
  EXPECT_EQ(s.near_solid_faces.size(), near);
  for (const NearSolidFace& n : s.near_solid_faces) {
    const Vec2 x = g.face_center(n.face);
    const double d = std::min({x.x(), 1 - x.x(), x.y(), 1 - x.y()});
    EXPECT_LT(d, 0.125);
    EXPECT_NEAR(n.normal.norm(), 1.0, 1e-12);
  }
}

// The CFL step's bound on a moving solid's speed: exact for a translation and for a rotation
// about the box's own centre (the corners are the fastest points), and never below the
// fastest of a dense sample of the box's points when both combine.
TEST(SolidGeometry, MaxSolidSpeedBoundsEveryPointOfTheMovingColliders) {
  const MacGrid g(Box2{Vec2(0, 0), Vec2(2, 1)}, 16, 8);
  const Shape box = Shape::box(Vec2(0.2, 0.3), Vec2(0.6, 0.5));  // centre (0.4, 0.4)
  auto geometry = [&](const RigidVelocity& v) {
    SolidGeometry s = build_solid_geometry(g, {box});
    s.collider_velocity = {v};
    return s;
  };
  auto fastest_point = [&](const RigidVelocity& v) {
    double fastest = 0.0;
    for (int i = 0; i <= 100; ++i)
      for (int j = 0; j <= 100; ++j)
        fastest = std::max(fastest, v.at(Vec2(0.2 + 0.004 * i, 0.3 + 0.002 * j)).norm());
    return fastest;
  };
  EXPECT_EQ(build_solid_geometry(g, {box}).max_solid_speed(g), 0.0) << "at rest";
  const RigidVelocity translation{Vec2(3.0, -4.0), 0.0, Vec2(0.4, 0.4)};
  EXPECT_DOUBLE_EQ(geometry(translation).max_solid_speed(g), 5.0);
  const RigidVelocity spin{Vec2::Zero(), -2.5, Vec2(0.4, 0.4)};
  EXPECT_DOUBLE_EQ(geometry(spin).max_solid_speed(g), 2.5 * std::hypot(0.2, 0.1));
  EXPECT_NEAR(geometry(spin).max_solid_speed(g), fastest_point(spin), 1e-12);
  for (const RigidVelocity& v : {RigidVelocity{Vec2(1.0, 0.5), 3.0, Vec2(0.2, 0.3)},
                                 RigidVelocity{Vec2(-0.3, 0.0), -7.0, Vec2(1.5, 0.9)}}) {
    const double bound = geometry(v).max_solid_speed(g);
    EXPECT_GE(bound, fastest_point(v));
    EXPECT_LE(bound, v.velocity.norm() + std::abs(v.angular) * 1.5) << "reach within 1.5 m";
  }
  // An inverted collider (a container) is unbounded: the domain's corners stand in for it.
  SolidGeometry container = build_solid_geometry(g, {Shape::circle(Vec2(1, 0.5), 0.45).inverted()});
  container.collider_velocity = {RigidVelocity{Vec2::Zero(), 1.0, Vec2(1.0, 0.5)}};
  EXPECT_DOUBLE_EQ(container.max_solid_speed(g), std::hypot(1.0, 0.5));
}

TEST(SolidGeometry, CircleFractionsIntegrateToTheCircleArea) {
  // The closed length of the x-faces in column i is the circle's chord at x = i h (to O(h^2)
  // away from tangency); summed times h it is the circle's area. Same for the y-faces.
  const double r = 0.2;
  for (int n : {64, 128}) {
    const MacGrid g(Box2{Vec2(0, 0), Vec2(1, 1)}, n, n);
    const SolidGeometry s = build_solid_geometry(g, {Shape::circle(Vec2(0.5, 0.5), r)});
    double closed_x = 0.0, closed_y = 0.0;
    for (FaceId f = 0; f < g.num_faces(); ++f) {
      const auto cells = g.face_cells(f);
      if (cells[0] == kNoCell || cells[1] == kNoCell) continue;
      const double closed = (1.0 - s.face_fluid_fraction[f]) * g.face_area(f);
      (g.face_axis(f) == Axis::kX ? closed_x : closed_y) += closed;
    }
    const double area = M_PI * r * r;
    EXPECT_NEAR(closed_x / n, area, 0.005 * area) << n;
    EXPECT_NEAR(closed_y / n, area, 0.005 * area) << n;
    EXPECT_FALSE(s.cut_solid_cells.empty());
    EXPECT_FALSE(s.collider_interior_faces.empty());
  }
}

}  // namespace
}  // namespace tide

namespace tide {
namespace {

TEST(CellScalarField, SamplesAndDifferentiatesALinearFieldExactlyInside) {
  const MacGrid g(Box2{Vec2(0, 0), Vec2(2, 1)}, 20, 10);
  auto f = [](const Vec2& x) { return 0.5 - 1.5 * x.x() + 2.25 * x.y(); };
  CellField values(g.num_cells());
  for (CellId c = 0; c < g.num_cells(); ++c) values[c] = f(g.cell_center(c));
  const CellScalarField field(g, values);
  for (const Vec2& x : {Vec2(0.31, 0.42), Vec2(1.5, 0.77), Vec2(0.2, 0.2), Vec2(1.73, 0.5)}) {
    EXPECT_NEAR(field.sample(x), f(x), 1e-12);
    EXPECT_NEAR(field.gradient(x).x(), -1.5, 1e-10);
    EXPECT_NEAR(field.gradient(x).y(), 2.25, 1e-10);
  }
  EXPECT_EQ(field[g.cell(3, 4)], values[g.cell(3, 4)]);
}

}  // namespace
}  // namespace tide
