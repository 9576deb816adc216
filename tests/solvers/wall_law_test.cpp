// The wall-law boundary stage (solvers/wall_law.h): Spalding's law of the wall and the stress it
// puts on the first row of tangential faces.
//
// Known answers: Spalding's formula gives y+ from u+ in closed form, so a u+ turned into a
// Reynolds number re_y = u+ y+ must come back; below y+ of about 1 the law is the viscous
// sublayer's u+ = y+ (u+ = sqrt(re_y)); above y+ of a few hundred, the log law
// u+ = ln(y+) / kappa + B. The stage's stress summed over the floor is u_tau^2 per unit length
// (rho = 1 in the face's update), to first order in dt.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "grids/mac_grid.h"
#include "grids/solid_geometry.h"
#include "solvers/wall_law.h"

namespace tide {
namespace {

// y+ of Spalding's law [S61] at u+.
double spalding_y_plus(double up) {
  const double k = kWallLawKappa * up;
  return up + std::exp(-kWallLawKappa * kWallLawB) * (std::expm1(k) - k - k * k / 2 - k * k * k / 6);
}

TEST(SpaldingLaw, RecoversUPlusFromItsOwnReynoldsNumber) {
  for (double up : {1e-3, 0.1, 1.0, 5.0, 11.0, 20.0, 30.0, 45.0, 80.0}) {
    const double re_y = up * spalding_y_plus(up);
    EXPECT_NEAR(spalding_u_plus(re_y), up, 1e-10 * up) << "u+ " << up;
  }
  EXPECT_EQ(spalding_u_plus(0.0), 0.0);
}

TEST(SpaldingLaw, IsTheViscousSublayerNearTheWallAndTheLogLawFarFromIt) {
  for (double re_y : {1e-6, 1e-4, 1e-2}) {  // y+ = u+ <= 0.1
    EXPECT_NEAR(spalding_u_plus(re_y), std::sqrt(re_y), 1e-6 * std::sqrt(re_y)) << re_y;
  }
  for (double y_plus : {300.0, 1e3, 1e4, 1e5}) {
    const double log_law = std::log(y_plus) / kWallLawKappa + kWallLawB;
    const double up = spalding_u_plus(log_law * y_plus);  // re_y = u+ y+, approximately
    const double y_plus_back = log_law * y_plus / up;
    EXPECT_NEAR(up, std::log(y_plus_back) / kWallLawKappa + kWallLawB, 0.01 * up) << y_plus;
  }
}

TEST(SpaldingLaw, FrictionVelocityGrowsWithSpeedAndIsZeroAtRest) {
  double last = 0.0;
  for (double speed : {1e-4, 1e-2, 0.1, 0.5, 1.0, 2.0, 10.0}) {
    const double u_tau = wall_friction_velocity(speed, 1e-3, 1e-6);
    EXPECT_GT(u_tau, last) << speed;
    // u+ > 1 (u_tau < speed) once re_y = y speed / nu is above f(1) = 1.0002 (u+ f(u+) = re_y).
    if (speed * 1e-3 / 1e-6 > 1.0) EXPECT_LT(u_tau, speed) << speed;
    last = u_tau;
  }
  EXPECT_EQ(wall_friction_velocity(0.0, 1e-3, 1e-6), 0.0);
  EXPECT_EQ(wall_friction_velocity(-1.0, 1e-3, 1e-6), wall_friction_velocity(1.0, 1e-3, 1e-6));
  // A huge Reynolds number stays finite (the Newton start is capped).
  EXPECT_TRUE(std::isfinite(wall_friction_velocity(1e6, 1.0, 1e-9)));
}

// An 8 x 8 grid over [0, 1]^2, the floor with the law of the wall, the other walls free-slip;
// every cell liquid except columns 5 and 6 (dry), u = 1 and v = 0.5 on every face. The floor's
// x-face i = 6 has dry cells on both sides; i = 5 and 7 have liquid on one side.
struct FloorCase {
  MacGrid grid{Box2{Vec2(0.0, 0.0), Vec2(1.0, 1.0)}, 8, 8};
  SolidGeometry solids;
  CellField liquid_phi;
  FaceField u;
  FloorCase() {
    WallMaterials walls;
    walls[kWallBottom].slip = SlipCondition::kWallLaw;
    solids = build_solid_geometry(grid, std::vector<Collider>{}, walls, 0.0);
    liquid_phi = CellField::Constant(grid.num_cells(), -0.1);
    for (Index j = 0; j < 8; ++j) liquid_phi[grid.cell(5, j)] = liquid_phi[grid.cell(6, j)] = 0.1;
    u = FaceField(grid.num_faces());
    for (FaceId f = 0; f < grid.num_faces(); ++f) u[f] = grid.face_axis(f) == Axis::kX ? 1.0 : 0.5;
  }
  // A bottom-row x-face (j = 0) inside the domain, with liquid on a side.
  bool wet_floor_face(FaceId f) const {
    const auto [i, j] = grid.face_ij(f);
    return grid.face_axis(f) == Axis::kX && j == 0 && i > 0 && i < 8 && i != 6;
  }
};

TEST(ApplyWallLaw, SlowsTheWetFirstRowAboveTheFloorByItsImplicitStressAndNothingElse) {
  FloorCase c;
  const double nu = 1e-3, dt = 0.01, y = 1.0 / 16.0;
  const FaceField before = c.u;
  apply_wall_law(c.grid, c.solids, nu, dt, c.liquid_phi, c.u);
  const double u_tau = wall_friction_velocity(1.0, y, nu);
  int slowed = 0;
  for (FaceId f = 0; f < c.grid.num_faces(); ++f) {
    if (c.wet_floor_face(f)) {
      EXPECT_DOUBLE_EQ(c.u[f], 1.0 / (1.0 + dt * u_tau * u_tau / (1.0 * 2.0 * y))) << f;
      ++slowed;
    } else {
      EXPECT_EQ(c.u[f], before[f]) << f;  // other rows, y-faces, the dry face i = 6
    }
  }
  EXPECT_EQ(slowed, 6);  // i = 1 .. 7 but 6
}

TEST(ApplyWallLaw, TheFloorsDragIsTheWallStressToFirstOrderInDt) {
  // Summed over the floor's wet faces, the momentum removed per unit time, (u - u_new) h 2y / dt
  // (rho = 1), is the wall stress u_tau^2 times the wetted length, up to O(dt).
  for (double dt : {1e-3, 1e-5}) {
    FloorCase c;
    const FaceField before = c.u;
    apply_wall_law(c.grid, c.solids, 1e-3, dt, c.liquid_phi, c.u);
    const double h = 1.0 / 8.0, y = h / 2.0;
    double drag = 0.0, length = 0.0;
    for (FaceId f = 0; f < c.grid.num_faces(); ++f) {
      if (!c.wet_floor_face(f)) continue;
      drag += (before[f] - c.u[f]) * h * 2.0 * y / dt;
      length += h;
    }
    const double u_tau = wall_friction_velocity(1.0, y, 1e-3);
    EXPECT_NEAR(drag, u_tau * u_tau * length, 20.0 * dt * u_tau * u_tau * length) << dt;
  }
}

TEST(ApplyWallLaw, NeverReversesTheFlowAndLeavesOtherSlipConditionsAlone) {
  FloorCase c;
  c.u = -c.u;  // flowing to -x
  EXPECT_TRUE(apply_wall_law(c.grid, c.solids, 1e-3, 1e6, c.liquid_phi, c.u));
  for (FaceId f = 0; f < c.grid.num_faces(); ++f) {
    if (!c.wet_floor_face(f)) continue;
    EXPECT_LT(c.u[f], 0.0);
    EXPECT_GT(c.u[f], -1e-3);
  }
  // No wall with the law: nothing changes, bit for bit.
  const MacGrid& g = c.grid;
  WallMaterials walls;
  walls[kWallBottom].slip = SlipCondition::kNo;
  const SolidGeometry no_slip = build_solid_geometry(g, std::vector<Collider>{}, walls, 0.0);
  FaceField u = FaceField::Constant(g.num_faces(), 0.7);
  EXPECT_FALSE(apply_wall_law(g, no_slip, 1e-3, 0.01, c.liquid_phi, u));
  for (FaceId f = 0; f < g.num_faces(); ++f) EXPECT_EQ(u[f], 0.7);
}

TEST(ApplyWallLaw, ActsOnTheTangentialFacesOfEachWallThatUsesIt) {
  // The left wall with the law: its first column of y-faces (i = 0) slows, at distance h/2 from
  // x = 0; the floor (free-slip here) is left alone.
  const MacGrid g(Box2{Vec2(0.0, 0.0), Vec2(1.0, 1.0)}, 8, 8);
  WallMaterials walls;
  walls[kWallLeft].slip = SlipCondition::kWallLaw;
  const SolidGeometry solids = build_solid_geometry(g, std::vector<Collider>{}, walls, 0.0);
  const CellField phi = CellField::Constant(g.num_cells(), -0.1);
  FaceField u = FaceField::Constant(g.num_faces(), 2.0);
  apply_wall_law(g, solids, 1e-3, 0.01, phi, u);
  const double u_tau = wall_friction_velocity(2.0, 1.0 / 16.0, 1e-3);
  for (FaceId f = 0; f < g.num_faces(); ++f) {
    const auto [i, j] = g.face_ij(f);
    const bool first_column = g.face_axis(f) == Axis::kY && i == 0 && j > 0 && j < 8;
    EXPECT_DOUBLE_EQ(u[f], first_column ? 2.0 / (1.0 + 0.01 * u_tau * u_tau / (2.0 / 8.0)) : 2.0)
        << f;
  }
}

}  // namespace
}  // namespace tide
