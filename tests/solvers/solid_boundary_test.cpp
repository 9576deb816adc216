// The solid boundary stage (solvers/solid_boundary.h): the friction law of the seed's Eq. (10)
// and the constraint of solid faces after extrapolation.
//
// On an 8 x 8 grid over [0,1]^2 without colliders, the faces within one cell of a wall are the
// tangential ones half a cell from it: x-faces in the bottom / top row (normals (0, +-1)) and
// y-faces in the left / right column (normals (+-1, 0)). At a bottom-row x-face (i h, h/2) the
// interpolated normal component is the mean of the four y-faces (i-1, 0), (i, 0), (i-1, 1),
// (i, 1); at a right-column y-face ((nx - 1/2) h, j h) it is the mean of x-faces
// (nx-1, j-1), (nx, j-1), (nx-1, j), (nx, j). Two of each four are wall faces.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <set>
#include <string>
#include <utility>

#include "grids/mac_grid.h"
#include "grids/solid_geometry.h"
#include "solvers/solid_boundary.h"
#include "solvers/solver_test_util.h"

namespace tide {
namespace {

const Box2 kUnit{Vec2(0.0, 0.0), Vec2(1.0, 1.0)};

enum class Side { kNone, kFloor, kCeiling, kLeft, kRight };

Side side_of(const MacGrid& g, FaceId f) {
  const auto [i, j] = g.face_ij(f);
  if (g.face_axis(f) == Axis::kX) {
    if (i == 0 || i == g.nx()) return Side::kNone;  // wall faces themselves
    if (j == 0) return Side::kFloor;
    if (j == g.ny() - 1) return Side::kCeiling;
  } else {
    if (j == 0 || j == g.ny()) return Side::kNone;
    if (i == 0) return Side::kLeft;
    if (i == g.nx() - 1) return Side::kRight;
  }
  return Side::kNone;
}

bool is_wall_face(const MacGrid& g, FaceId f) {
  const auto [i, j] = g.face_ij(f);
  return g.face_axis(f) == Axis::kX ? (i == 0 || i == g.nx()) : (j == 0 || j == g.ny());
}

// (u0, v0) on every face; wall faces set to `wall` (u0/v0 themselves, or 0 as after
// constrain_solid_faces).
FaceField uniform(const MacGrid& g, double u0, double v0, bool walls_zero) {
  FaceField u(g.num_faces());
  for (FaceId f = 0; f < g.num_faces(); ++f) {
    u[f] = g.face_axis(f) == Axis::kX ? u0 : v0;
    if (walls_zero && is_wall_face(g, f)) u[f] = 0.0;
  }
  return u;
}

TEST(SolidGeometry, NearWallFacesAreTheTangentialFacesHalfACellFromAWall) {
  // The precondition of the hand-computed values below; on square cells and on cells up to
  // three times as tall as wide or as wide as tall (the first row above the floor is h_y / 2
  // from it, not within the smaller side h_x when h_y >= 2 h_x: those grids had no near faces
  // on the floor and ceiling, or none on the side walls, and in their corners the first floor
  // face, nearer the side wall in metres, belonged to the side wall).
  for (const auto& [nx, ny] : {std::pair{8, 8}, std::pair{8, 4}, std::pair{8, 3}, std::pair{3, 8}}) {
    SCOPED_TRACE(std::to_string(nx) + " x " + std::to_string(ny));
    const MacGrid g(kUnit, nx, ny);
    const SolidGeometry solids = build_solid_geometry(g, {});
    std::set<FaceId> expected;
    for (FaceId f = 0; f < g.num_faces(); ++f)
      if (side_of(g, f) != Side::kNone) expected.insert(f);
    ASSERT_EQ(expected.size(), static_cast<std::size_t>(2 * (nx - 1) + 2 * (ny - 1)));
    std::set<FaceId> got;
    for (const NearSolidFace& nf : solids.near_solid_faces) {
      got.insert(nf.face);
      const Vec2 want = side_of(g, nf.face) == Side::kFloor     ? Vec2(0, 1)
                        : side_of(g, nf.face) == Side::kCeiling ? Vec2(0, -1)
                        : side_of(g, nf.face) == Side::kLeft    ? Vec2(1, 0)
                                                                : Vec2(-1, 0);
      EXPECT_EQ(nf.normal, want) << nf.face;
    }
    EXPECT_EQ(got, expected);
    // x = 0, 1 and y = 0, 1
    EXPECT_EQ(solids.wall_faces.size(), static_cast<std::size_t>(2 * nx + 2 * ny));
  }
}

// Friction 0 (free slip) on a random face field leaves every face bitwise as it was.
void expect_zero_friction_leaves_the_field_bitwise(const MacGrid& g, const SolidGeometry& solids,
                                                   std::uint32_t seed) {
  FaceField u = testing::random_face_field(g, seed);
  const FaceField before = u;
  apply_friction(g, solids, 0.0, false, u);
  EXPECT_EQ(std::memcmp(u.data(), before.data(), sizeof(double) * u.size()), 0);
}

TEST(ApplyFriction, ZeroFrictionLeavesTheFieldBitwiseUntouched) {
  const MacGrid g(kUnit, 8, 8);
  expect_zero_friction_leaves_the_field_bitwise(
      g, build_solid_geometry(g, {Shape::circle(Vec2(0.5, 0.5), 0.2)}), 1);
}

TEST(ApplyFriction, FiniteFrictionReducesTheTangentialSpeedByLambdaTimesThePressingSpeed) {
  // Uniform (u0, v0) = (2, -1), lambda = 0.2: fluid presses into the floor (v_n = -1 < 0) and
  // into the right wall (v_n = -u0 < 0); it moves away from the ceiling and the left wall.
  //   walls carrying the uniform field: floor v_n = -1   -> u = 2 - 0.2 * 1   = 1.8
  //                                      right v_n = -2   -> |v| = 1 - 0.2 * 2 = 0.6
  //   walls zeroed (two of the four interpolation samples are 0, so v_n is halved):
  //                                      floor v_n = -0.5 -> u = 2 - 0.2 * 0.5 = 1.9
  //                                      right v_n = -1   -> |v| = 1 - 0.2 * 1 = 0.8
  // Faces moving away and all other faces are untouched bitwise.
  const MacGrid g(kUnit, 8, 8);
  const SolidGeometry solids = build_solid_geometry(g, {});
  const double lambda = 0.2;
  for (bool walls_zero : {false, true}) {
    SCOPED_TRACE(walls_zero ? "walls zero" : "walls uniform");
    FaceField u = uniform(g, 2.0, -1.0, walls_zero);
    const FaceField before = u;
    apply_friction(g, solids, lambda, false, u);
    const double floor_u = walls_zero ? 1.9 : 1.8;
    const double right_v = walls_zero ? -0.8 : -0.6;
    for (FaceId f = 0; f < g.num_faces(); ++f) {
      switch (side_of(g, f)) {
        case Side::kFloor: EXPECT_NEAR(u[f], floor_u, 1e-14) << f; break;
        case Side::kRight: EXPECT_NEAR(u[f], right_v, 1e-14) << f; break;
        default: EXPECT_EQ(u[f], before[f]) << f;  // ceiling, left wall, interior, walls
      }
    }
  }
}

TEST(ApplyFriction, LargeFrictionStopsButNeverReversesTheTangentialMotion) {
  // lambda = 5 would reduce the speed below zero: the law clamps at 0. Infinite friction stops
  // the tangential motion of fluid pressing in and still leaves fluid moving away untouched.
  const MacGrid g(kUnit, 8, 8);
  const SolidGeometry solids = build_solid_geometry(g, {});
  for (double lambda : {5.0, std::numeric_limits<double>::infinity()}) {
    SCOPED_TRACE(lambda);
    FaceField u = uniform(g, 2.0, -1.0, true);
    const FaceField before = u;
    apply_friction(g, solids, lambda, false, u);
    for (FaceId f = 0; f < g.num_faces(); ++f) {
      const Side s = side_of(g, f);
      if (s == Side::kFloor || s == Side::kRight)
        EXPECT_EQ(u[f], 0.0) << f;
      else
        EXPECT_EQ(u[f], before[f]) << f;
    }
  }
}

TEST(ApplyFriction, FluidMovingAwayFromEveryWallIsUntouched) {
  // The flow converging on the centre, u = 1/2 - x, v = 1/2 - y: at every near-wall face the
  // interpolated normal component points away from the wall (v_n > 0), so even infinite
  // friction leaves the field bitwise untouched.
  const MacGrid g(kUnit, 8, 8);
  const SolidGeometry solids = build_solid_geometry(g, {});
  FaceField u(g.num_faces());
  for (FaceId f = 0; f < g.num_faces(); ++f) {
    const Vec2 x = g.face_center(f);
    u[f] = g.face_axis(f) == Axis::kX ? 0.5 - x.x() : 0.5 - x.y();
  }
  const FaceField before = u;
  apply_friction(g, solids, std::numeric_limits<double>::infinity(), false, u);
  EXPECT_EQ(std::memcmp(u.data(), before.data(), sizeof(double) * u.size()), 0);
}

TEST(ApplyFriction, CircleColliderUsesTheRadialNormal) {
  // Uniform (u0, v0) everywhere, so the interpolated velocity at every face is (u0, v0). At each
  // near-collider face the stored normal is the radial unit vector (to 1e-6, finite differences)
  // and the face gets v_n n + max(1 - lambda max(-v_n, 0) / |v_t|, 0) v_t, own component.
  const MacGrid g(kUnit, 32, 32);
  const Vec2 c(0.5, 0.5);
  const SolidGeometry solids = build_solid_geometry(g, {Shape::circle(c, 0.2)});
  const Vec2 v(1.2, -0.7);
  const double lambda = 0.6;
  FaceField u = uniform(g, v.x(), v.y(), false);
  const FaceField before = u;
  apply_friction(g, solids, lambda, false, u);
  std::set<FaceId> near;
  int pressing = 0, away = 0;
  for (const NearSolidFace& nf : solids.near_solid_faces) {
    near.insert(nf.face);
    const Vec2 x = g.face_center(nf.face);
    const double to_wall = std::min({x.x(), 1.0 - x.x(), x.y(), 1.0 - x.y()});
    Vec2 n = nf.normal;  // a wall's normal (checked in the 8 x 8 test) ...
    if ((x - c).norm() - 0.2 < to_wall) {  // ... unless the collider is nearer: radial
      n = (x - c).normalized();
      EXPECT_NEAR((nf.normal - n).norm(), 0.0, 1e-6) << nf.face;
    }
    const double vn = v.dot(n);
    const Vec2 vt = v - vn * n;
    const double scale = std::max(1.0 - lambda * std::max(-vn, 0.0) / vt.norm(), 0.0);
    const int a = axis_index(g.face_axis(nf.face));
    EXPECT_NEAR(u[nf.face], vn * n[a] + scale * vt[a], 1e-6) << nf.face;
    (vn < 0.0 ? pressing : away)++;
  }
  EXPECT_GT(pressing, 10);
  EXPECT_GT(away, 10);
  for (FaceId f = 0; f < g.num_faces(); ++f)
    if (!near.count(f)) { EXPECT_EQ(u[f], before[f]) << f; }
}

TEST(ConstrainSolidFaces, ZeroesWallFacesAndRemovesTheNormalPartInsideColliders) {
  const MacGrid g(kUnit, 32, 32);
  const Vec2 c(0.5, 0.5);
  const SolidGeometry solids = build_solid_geometry(g, {Shape::circle(c, 0.2)});
  ASSERT_FALSE(solids.collider_interior_faces.empty());
  // Walls: a random field; every wall face becomes 0.
  {
    const SolidGeometry walls_only = build_solid_geometry(g, {});
    std::mt19937 rng(2);
    std::uniform_real_distribution<double> r(-1.0, 1.0);
    FaceField u(g.num_faces());
    for (FaceId f = 0; f < g.num_faces(); ++f) u[f] = r(rng);
    const FaceField before = u;
    constrain_solid_faces(g, walls_only, u);
    for (FaceId f = 0; f < g.num_faces(); ++f) {
      if (is_wall_face(g, f))
        EXPECT_EQ(u[f], 0.0) << f;
      else
        EXPECT_EQ(u[f], before[f]) << f;
    }
  }
  // Collider: uniform (u0, v0) (walls included); each interior face gets the tangential part
  // of (u0, v0) about its normal, all computed from the field before the call (a face updated
  // earlier must not change a later face's interpolated velocity).
  const Vec2 v(0.9, 1.4);
  FaceField u = uniform(g, v.x(), v.y(), false);
  const FaceField before = u;
  constrain_solid_faces(g, solids, u);
  std::set<FaceId> inside;
  for (const NearSolidFace& nf : solids.collider_interior_faces) {
    inside.insert(nf.face);
    EXPECT_EQ(solids.face_fluid_fraction[nf.face], 0.0);
    const Vec2 t = v - v.dot(nf.normal) * nf.normal;
    EXPECT_NEAR(u[nf.face], t[axis_index(g.face_axis(nf.face))], 1e-14) << nf.face;
    EXPECT_NEAR((nf.normal - (g.face_center(nf.face) - c).normalized()).norm(), 0.0, 1e-6);
  }
  for (FaceId f = 0; f < g.num_faces(); ++f) {
    if (is_wall_face(g, f)) {
      EXPECT_EQ(u[f], 0.0) << f;
    } else if (!inside.count(f)) {
      EXPECT_EQ(u[f], before[f]) << f;
    }
  }
}


// --- Per-surface slip and friction, moving solids (issue 9) ---------------------------------

// A box collider [0.25, 0.75] x [0.25, 0.5] on a 16 x 16 grid over the unit square, moving at
// (0.3, 0.1) m/s, with the given material; the walls keep the default material.
SolidGeometry moving_box(const MacGrid& g, BoundaryMaterial material, Vec2 velocity) {
  Collider c{Shape::box(Vec2(0.25, 0.25), Vec2(0.75, 0.5)), ColliderMotion{}, material};
  c.motion.velocity = velocity;
  return build_solid_geometry(g, {c}, WallMaterials{}, 0.0);
}

// Tangential velocity relative to the solid at each of the collider's near faces: the face's
// own component along the tangent, for the faces on the box's flat top (normal (0, 1)).
TEST(ApplyFriction, NoSlipDrivesTheTangentialVelocityToTheMovingSolidsVelocity) {
  const MacGrid g(kUnit, 16, 16);
  const Vec2 us(0.3, 0.1);
  for (bool pressing : {true, false}) {
    SCOPED_TRACE(pressing ? "pressing into the solid" : "moving away");
    const SolidGeometry solids = moving_box(g, BoundaryMaterial{std::nullopt, SlipCondition::kNo}, us);
    FaceField u = uniform(g, 2.0, pressing ? -1.0 : 1.0, true);
    apply_friction(g, solids, 0.0, false, u);
    int checked = 0;
    for (const NearSolidFace& nf : solids.near_solid_faces) {
      if (nf.surface != kFirstCollider || nf.normal != Vec2(0, 1)) continue;
      if (g.face_axis(nf.face) != Axis::kX) continue;  // the tangential component on the top
      EXPECT_NEAR(u[nf.face], us.x(), 1e-14) << nf.face;
      ++checked;
    }
    EXPECT_GE(checked, 6);
  }
}

TEST(ApplyFriction, InfiniteFrictionOfAPressingFluidGivesTheSolidsTangentialVelocity) {
  // Per-collider friction .inf (the scene's default stays 0): fluid pressing into the moving
  // box, (2, -1) against its velocity (0.3, 0.1), leaves the top faces at the box's 0.3.
  const MacGrid g(kUnit, 16, 16);
  const Vec2 us(0.3, 0.1);
  const SolidGeometry solids = moving_box(
      g, BoundaryMaterial{std::numeric_limits<double>::infinity(), SlipCondition::kFree}, us);
  FaceField u = uniform(g, 2.0, -1.0, true);
  apply_friction(g, solids, 0.0, false, u);
  int checked = 0;
  for (const NearSolidFace& nf : solids.near_solid_faces)
    if (nf.surface == kFirstCollider && nf.normal == Vec2(0, 1) &&
        g.face_axis(nf.face) == Axis::kX) {
      EXPECT_NEAR(u[nf.face], us.x(), 1e-14) << nf.face;
      ++checked;
    }
  EXPECT_GE(checked, 6);
}

TEST(ApplyFriction, FreeSlipWithZeroFrictionLeavesAMovingSolidsNeighboursBitwiseUntouched) {
  const MacGrid g(kUnit, 16, 16);
  const SolidGeometry solids =
      moving_box(g, BoundaryMaterial{0.0, SlipCondition::kFree}, Vec2(0.3, 0.1));
  ASSERT_TRUE(solids.has_moving_solids());
  expect_zero_friction_leaves_the_field_bitwise(g, solids, 3);
}

TEST(ApplyFriction, PerWallMaterialsActOnTheirWallOnly) {
  // Left wall no-slip, floor friction .inf, the rest default (friction 0): uniform (2, -1)
  // (walls zeroed) loses its tangential part at the left wall (v -> 0 on the left column's
  // y-faces) and at the floor (pressing in: u -> 0); ceiling and right wall are untouched.
  const MacGrid g(kUnit, 8, 8);
  WallMaterials walls;
  walls[kWallLeft].slip = SlipCondition::kNo;
  walls[kWallBottom].friction = std::numeric_limits<double>::infinity();
  const SolidGeometry solids = build_solid_geometry(g, std::vector<Collider>{}, walls, 0.0);
  FaceField u = uniform(g, 2.0, -1.0, true);
  const FaceField before = u;
  apply_friction(g, solids, 0.0, false, u);
  for (FaceId f = 0; f < g.num_faces(); ++f) {
    switch (side_of(g, f)) {
      case Side::kLeft: EXPECT_NEAR(u[f], 0.0, 1e-15) << f; break;
      case Side::kFloor: EXPECT_EQ(u[f], 0.0) << f; break;
      default: EXPECT_EQ(u[f], before[f]) << f;
    }
  }
}

TEST(ApplyFriction, LeavesAViscousFluidsNoSlipWallsToTheViscosityStage) {
  // The same left no-slip wall and a no-slip moving box: for a viscous fluid the wall's faces
  // are untouched (the viscosity stage imposes u = 0 at the wall itself, solvers/viscosity.h),
  // the collider's still take its velocity; for an inviscid fluid the wall's are zeroed as above.
  const MacGrid g(kUnit, 16, 16);
  WallMaterials walls;
  walls[kWallLeft].slip = SlipCondition::kNo;
  const Vec2 us(0.3, 0.1);
  Collider box{Shape::box(Vec2(0.25, 0.25), Vec2(0.75, 0.5)), ColliderMotion{},
               BoundaryMaterial{std::nullopt, SlipCondition::kNo}};
  box.motion.velocity = us;
  const SolidGeometry solids = build_solid_geometry(g, {box}, walls, 0.0);
  for (bool viscous : {true, false}) {
    SCOPED_TRACE(viscous ? "viscous" : "inviscid");
    FaceField u = uniform(g, 2.0, -1.0, true);
    const FaceField before = u;
    apply_friction(g, solids, 0.0, viscous, u);
    int wall = 0, collider = 0;
    for (const NearSolidFace& nf : solids.near_solid_faces) {
      if (nf.surface == kWallLeft && g.face_axis(nf.face) == Axis::kY) {
        if (viscous) { EXPECT_EQ(u[nf.face], before[nf.face]) << nf.face; }
        else { EXPECT_NEAR(u[nf.face], 0.0, 1e-15) << nf.face; }
        ++wall;
      }
      if (nf.surface == kFirstCollider && nf.normal == Vec2(0, 1) && g.face_axis(nf.face) == Axis::kX) {
        EXPECT_NEAR(u[nf.face], us.x(), 1e-14) << nf.face;
        ++collider;
      }
    }
    EXPECT_GE(wall, 10);
    EXPECT_GE(collider, 6);
  }
}

TEST(ConstrainSolidFaces, FacesInsideAMovingColliderTakeItsNormalVelocity) {
  // Interior faces of the moving box: the normal part of the velocity is the box's. With the
  // fluid at rest around it, the top's interior y-faces get the box's 0.1 and the side's
  // interior x-faces its 0.3 (the tangential part, 0 here, is kept).
  const MacGrid g(kUnit, 16, 16);
  const Vec2 us(0.3, 0.1);
  const SolidGeometry solids = moving_box(g, BoundaryMaterial{}, us);
  FaceField u = FaceField::Zero(g.num_faces());
  constrain_solid_faces(g, solids, u);
  int checked = 0;
  for (const NearSolidFace& nf : solids.collider_interior_faces) {
    const int a = axis_index(g.face_axis(nf.face));
    if (std::abs(nf.normal[a]) != 1.0) continue;  // faces along an axis-aligned normal only
    EXPECT_NEAR(u[nf.face], us[a], 1e-14) << nf.face;
    ++checked;
  }
  EXPECT_GE(checked, 10);
}

TEST(SolidGeometry, MovingColliderGivesItsNormalVelocityToThePartlyCoveredFaces) {
  // Rotation about the box's centre at 2 rad/s: a face partly inside gets the normal component
  // of omega x r at its centre; open faces and walls 0.
  const MacGrid g(kUnit, 16, 16);
  Collider c{Shape::box(Vec2(0.3, 0.3), Vec2(0.7, 0.6)), ColliderMotion{}, BoundaryMaterial{}};
  c.motion.angular_velocity = 2.0;
  c.motion.rotation_center = Vec2(0.5, 0.45);
  const double t = 0.1;
  const SolidGeometry solids = build_solid_geometry(g, {c}, WallMaterials{}, t);
  ASSERT_TRUE(solids.has_moving_solids());
  for (FaceId f = 0; f < g.num_faces(); ++f) {
    const Vec2 x = g.face_center(f);
    const Vec2 r = x - Vec2(0.5, 0.45);
    const Vec2 v = 2.0 * Vec2(-r.y(), r.x());
    if (solids.face_fluid_fraction[f] >= 1.0 || is_wall_face(g, f))
      EXPECT_EQ(solids.face_solid_velocity[f], 0.0) << f;
    else
      EXPECT_NEAR(solids.face_solid_velocity[f], v[axis_index(g.face_axis(f))], 1e-14) << f;
  }
  // The geometry is that of time t: the box turned by 0.2 rad about its centre.
  const Shape at_t = c.shape.moved(Vec2::Zero(), 0.2, Vec2(0.5, 0.45));
  for (NodeId n = 0; n < g.num_nodes(); ++n)
    EXPECT_NEAR(solids.collider_phi_nodes[n], at_t.signed_distance(g.node_position(n)), 1e-14);
}

}  // namespace
}  // namespace tide
