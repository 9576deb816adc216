// The wall-law boundary stage (solvers/wall_law.h): Spalding's law of the wall and the stress it
// puts on the first row of tangential faces.
//
// Known answers: values of Spalding's formula with kappa = 0.41, B = 5.2 computed apart from the
// code (u+ = 10 at y+ = 14.1923; y+ = 1000 at u+ = 22.0447); its limits, the viscous sublayer's
// u+ = y+ and the log law u+ = ln(y+) / kappa + B; a u+ turned into re_y = u+ y+ by the formula
// coming back. The stage in the laminar limit must give the no-slip wall's viscous term of the
// implicit viscosity solve (solvers/viscosity.h: 2 dt nu / h^2 on the diagonal), which checks
// the face's distance and control volume independently of the stage's own formula.

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include "grids/mac_grid.h"
#include "grids/solid_geometry.h"
#include "solvers/viscosity.h"
#include "solvers/wall_law.h"

namespace tide {
namespace {

// y+ of Spalding's law [S61] at u+.
double spalding_y_plus(double up) {
  const double k = kWallLawKappa * up;
  return up + std::exp(-kWallLawKappa * kWallLawB) * (std::expm1(k) - k - k * k / 2 - k * k * k / 6);
}

TEST(SpaldingLaw, MatchesValuesComputedApartWithTheStandardConstants) {
  EXPECT_EQ(kWallLawKappa, 0.41);
  EXPECT_EQ(kWallLawB, 5.2);
  EXPECT_NEAR(spalding_y_plus(10.0), 14.192322, 1e-6);
  EXPECT_NEAR(spalding_y_plus(20.0), 435.839045, 1e-6);
  EXPECT_NEAR(spalding_u_plus(10.0 * 14.192322), 10.0, 1e-6);  // re_y = u+ y+
  EXPECT_NEAR(spalding_u_plus(22.044730 * 1000.0), 22.044730, 1e-6);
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
  // The log law: within 0.3% of u+ at y+ = 300 and 1000, within 0.02% from 1e4 on (what is
  // left there is the formula's -u+ and polynomial terms against e^(kappa u+)).
  for (double y_plus : {300.0, 1e3, 1e4, 1e5}) {
    const double log_law = std::log(y_plus) / kWallLawKappa + kWallLawB;
    const double up = spalding_u_plus(log_law * y_plus);  // re_y = u+ y+, approximately
    const double y_plus_back = log_law * y_plus / up;
    EXPECT_NEAR(up, std::log(y_plus_back) / kWallLawKappa + kWallLawB,
                (y_plus < 1e4 ? 3e-3 : 2e-4) * up)
        << y_plus;
  }
}

// u_tau = U / u+ with u+ y+(u+) = re_y = U y / nu (y+ = y u_tau / nu, u+ = U / u_tau), u+ found
// here by bisection on the test's own Spalding formula, from the viscous sublayer to the log
// layer.
TEST(SpaldingLaw, FrictionVelocityIsTheSpeedOverTheBisectedUPlus) {
  for (const auto& [speed, y, nu] : {std::array{1.0, 1.0 / 16.0, 1e-3}, std::array{0.01, 1e-3, 1e-6},
                                     std::array{2.5, 2e-3, 1e-6}, std::array{1e-3, 1e-4, 1e-6},
                                     std::array{30.0, 0.5, 1e-6}}) {
    const double re_y = speed * y / nu;
    double lo = 0.0, hi = 200.0;  // u+ * y+(u+) grows with u+
    for (int i = 0; i < 200; ++i) {
      const double mid = 0.5 * (lo + hi);
      (mid * spalding_y_plus(mid) < re_y ? lo : hi) = mid;
    }
    const double u_plus = 0.5 * (lo + hi);
    EXPECT_NEAR(wall_friction_velocity(speed, y, nu), speed / u_plus, 1e-9 * speed / u_plus)
        << "U " << speed << ", y " << y << ", nu " << nu << ": re_y " << re_y << ", u+ " << u_plus;
  }
}

TEST(SpaldingLaw, FrictionVelocityGrowsWithSpeedAndIsZeroAtRest) {
  double last = 0.0;
  for (double speed : {1e-4, 1e-2, 0.1, 0.5, 1.0, 2.0, 10.0}) {
    const double u_tau = wall_friction_velocity(speed, 1e-3, 1e-6);
    EXPECT_GT(u_tau, last) << speed;
    // u+ > 1 (u_tau < speed) once re_y = y speed / nu is above f(1) = 1.0002 (u+ f(u+) = re_y).
    if (speed * 1e-3 / 1e-6 > 1.0) {
      EXPECT_LT(u_tau, speed) << speed;
    }
    last = u_tau;
  }
  EXPECT_EQ(wall_friction_velocity(0.0, 1e-3, 1e-6), 0.0);
  EXPECT_EQ(wall_friction_velocity(-1.0, 1e-3, 1e-6), wall_friction_velocity(1.0, 1e-3, 1e-6));
  // A huge Reynolds number stays finite (the Newton start is capped); NaN is passed on.
  EXPECT_TRUE(std::isfinite(wall_friction_velocity(1e6, 1.0, 1e-9)));
  EXPECT_TRUE(std::isfinite(spalding_u_plus(1e38)));
  EXPECT_TRUE(std::isnan(spalding_u_plus(std::numeric_limits<double>::quiet_NaN())));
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

TEST(ApplyWallLaw, BrakesTheWetFirstRowAboveTheFloorByItsImplicitStressAndNothingElse) {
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

// Cells three times as tall as wide (8 x 3 over the unit square): the first row above the
// floor is at h_y / 2 = 1/6, beyond the smaller side h_x = 1/8 but within its own spacing; it is
// braked as on square cells (it was left alone when the row was sought within h_x).
TEST(ApplyWallLaw, FindsTheFirstRowOnCellsTallerThanWide) {
  const MacGrid grid(Box2{Vec2(0.0, 0.0), Vec2(1.0, 1.0)}, 8, 3);
  WallMaterials walls;
  walls[kWallBottom].slip = SlipCondition::kWallLaw;
  const SolidGeometry solids = build_solid_geometry(grid, std::vector<Collider>{}, walls, 0.0);
  const CellField liquid_phi = CellField::Constant(grid.num_cells(), -0.1);
  FaceField u(grid.num_faces());
  for (FaceId f = 0; f < grid.num_faces(); ++f) u[f] = grid.face_axis(f) == Axis::kX ? 1.0 : 0.5;
  const FaceField before = u;
  const double nu = 1e-3, dt = 0.01, y = 1.0 / 6.0;
  apply_wall_law(grid, solids, nu, dt, liquid_phi, u);
  const double u_tau = wall_friction_velocity(1.0, y, nu);
  int slowed = 0;
  for (FaceId f = 0; f < grid.num_faces(); ++f) {
    const auto [i, j] = grid.face_ij(f);
    if (grid.face_axis(f) == Axis::kX && j == 0 && i > 0 && i < 8) {
      EXPECT_DOUBLE_EQ(u[f], 1.0 / (1.0 + dt * u_tau * u_tau / (2.0 * y))) << f;
      ++slowed;
    } else {
      EXPECT_EQ(u[f], before[f]) << f;
    }
  }
  EXPECT_EQ(slowed, 7);
}

TEST(ApplyWallLaw, InTheLaminarLimitIsTheNoSlipWallTermOfTheViscositySolve) {
  // A speed so small that y+ << 1: u+ = y+, tau = mu u / y, and the stage's factor
  // 1 + dt u_tau^2 / (u 2y) = 1 + dt nu / (2 y^2). The viscosity system's diagonal at a floor
  // face gains 2 c = 2 dt nu / h^2 when the walls are no-slip (ghost -u half a spacing below).
  FloorCase c;
  const double nu = 1e-3, dt = 0.01, speed = 1e-7;  // re_y = (1/16) 1e-7 / 1e-3 = 6e-6
  const ViscosityParams free{.viscosity = nu * 1000.0, .density = 1000.0, .no_slip_walls = false};
  ViscosityParams no_slip = free;
  no_slip.no_slip_walls = true;
  const SolidGeometry plain = build_solid_geometry(c.grid, std::vector<Collider>{}, WallMaterials{}, 0.0);
  const CellField all_liquid = CellField::Constant(c.grid.num_cells(), -0.1);
  const FaceField u0 = FaceField::Constant(c.grid.num_faces(), speed);
  const ViscositySystem a = assemble_viscosity_system(c.grid, plain, all_liquid, u0, dt, free);
  const ViscositySystem b = assemble_viscosity_system(c.grid, plain, all_liquid, u0, dt, no_slip);
  ASSERT_EQ(a.row_face, b.row_face);
  FaceField u = u0;
  apply_wall_law(c.grid, c.solids, nu, dt, all_liquid, u);
  int compared = 0;
  for (std::size_t row = 0; row < a.row_face.size(); ++row) {
    const FaceId f = a.row_face[row];
    const auto [i, j] = c.grid.face_ij(f);
    if (c.grid.face_axis(f) != Axis::kX || j != 0) continue;  // the floor's x-faces (all wet here)
    const auto r = static_cast<Eigen::Index>(row);
    const double wall_term = b.matrix.coeff(r, r) - a.matrix.coeff(r, r);
    EXPECT_NEAR(u0[f] / u[f] - 1.0, wall_term, 1e-5 * wall_term) << f;
    ++compared;
  }
  EXPECT_EQ(compared, 7);  // the floor's x-faces i = 1 .. 7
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
  // One wall at a time with the law: its first row of tangential faces slows, at h/2 from it
  // (x-faces in row 0 / 7 for the floor / ceiling, y-faces in column 0 / 7 for the left / right
  // wall); every other face, the other walls' included, keeps its value.
  const MacGrid g(Box2{Vec2(0.0, 0.0), Vec2(1.0, 1.0)}, 8, 8);
  const CellField phi = CellField::Constant(g.num_cells(), -0.1);
  const double factor = 1.0 + 0.01 * std::pow(wall_friction_velocity(2.0, 1.0 / 16.0, 1e-3), 2) /
                                  (2.0 / 8.0);
  for (int wall : {kWallLeft, kWallRight, kWallBottom, kWallTop}) {
    WallMaterials walls;
    walls[static_cast<std::size_t>(wall)].slip = SlipCondition::kWallLaw;
    const SolidGeometry solids = build_solid_geometry(g, std::vector<Collider>{}, walls, 0.0);
    FaceField u = FaceField::Constant(g.num_faces(), 2.0);
    apply_wall_law(g, solids, 1e-3, 0.01, phi, u);
    int slowed = 0;
    for (FaceId f = 0; f < g.num_faces(); ++f) {
      const auto [i, j] = g.face_ij(f);
      const bool x_face = g.face_axis(f) == Axis::kX;
      const bool first_row =
          wall == kWallBottom   ? x_face && j == 0 && i > 0 && i < 8
          : wall == kWallTop    ? x_face && j == 7 && i > 0 && i < 8
          : wall == kWallLeft   ? !x_face && i == 0 && j > 0 && j < 8
                                : !x_face && i == 7 && j > 0 && j < 8;
      EXPECT_DOUBLE_EQ(u[f], first_row ? 2.0 / factor : 2.0) << "wall " << wall << " face " << f;
      slowed += first_row;
    }
    EXPECT_EQ(slowed, 7) << wall;
  }
}

}  // namespace
}  // namespace tide
