// Implicit (backward-Euler) viscosity on faces (solvers/viscosity.h).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
#include <string>

#include "grids/mac_grid.h"
#include "grids/solid_geometry.h"
#include "solvers/linear_solver_registry.h"
#include "solvers/solid_boundary.h"
#include "solvers/viscosity.h"
#include "solvers/solver_test_util.h"

namespace tide {
namespace {

using testing::phi_of;

const Box2 kUnit{Vec2(0.0, 0.0), Vec2(1.0, 1.0)};

std::unique_ptr<LinearSolver> solver(double tolerance) {
  return make_linear_solver(
      LinearSolverConfig{.name = "cg", .tolerance = tolerance, .max_iterations = 5000});
}


// Liquid in the cells with i in [i0, i1], j in [j0, j1] (phi -1 there, +1 elsewhere).
CellField block_phi(const MacGrid& grid, Index i0, Index i1, Index j0, Index j1) {
  CellField phi = CellField::Ones(grid.num_cells());
  for (Index j = j0; j <= j1; ++j)
    for (Index i = i0; i <= i1; ++i) phi[grid.cell(i, j)] = -1.0;
  return phi;
}

TEST(AssembleViscositySystem, MatrixIsExactlySymmetricWithUnitDominatedDiagonal) {
  // Pool + drop + a circle collider (Dirichlet neighbours), both wall conditions. Checked:
  // A == A^T bitwise; diagonal >= 1; by hand, a bulk face has diagonal 1 + 4c and four -c
  // entries with c = dt nu / h^2; the right-hand side is the old velocity (static solids).
  const MacGrid grid(kUnit, 32, 32);
  const SolidGeometry solids = build_solid_geometry(grid, {Shape::circle(Vec2(0.7, 0.2), 0.1)});
  const CellField phi = phi_of(grid, Shape::union_of({Shape::box(Vec2(-1, -1), Vec2(2, 0.41)),
                                                      Shape::circle(Vec2(0.35, 0.72), 0.14)}));
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> v(-1.0, 1.0);
  FaceField u(grid.num_faces());
  for (FaceId f = 0; f < grid.num_faces(); ++f) u[f] = v(rng);
  const double dt = 0.02, mu = 3.0, rho = 1000.0;
  const double c = dt * mu / rho * 32.0 * 32.0;
  for (bool no_slip : {false, true}) {
    SCOPED_TRACE(no_slip ? "no-slip" : "free-slip");
    const ViscositySystem sys = assemble_viscosity_system(
        grid, solids, phi, u, dt, {.viscosity = mu, .density = rho, .no_slip_walls = no_slip});
    const Index n = static_cast<Index>(sys.row_face.size());
    ASSERT_GT(n, 800);
    ASSERT_EQ(sys.matrix.rows(), n);
    int bulk = 0;
    for (Index row = 0; row < n; ++row) {
      EXPECT_EQ(sys.rhs[row], u[sys.row_face[row]]);
      if (row > 0) { EXPECT_LT(sys.row_face[row - 1], sys.row_face[row]); }
      double diagonal = 0.0;
      for (SparseMatrix::InnerIterator it(sys.matrix, row); it; ++it) {
        EXPECT_EQ(it.value(), sys.matrix.coeff(it.col(), row)) << row << " " << it.col();
        if (it.col() == row) diagonal = it.value();
        else { EXPECT_LT(it.value(), 0.0); }
      }
      EXPECT_GE(diagonal, 1.0) << row;
      const auto [i, j] = grid.face_ij(sys.row_face[row]);
      if (grid.face_axis(sys.row_face[row]) == Axis::kX && i == 12 && j == 6) {
        ++bulk;
        EXPECT_NEAR(diagonal, 1.0 + 4.0 * c, 1e-14);
        EXPECT_EQ(sys.matrix.row(row).nonZeros(), 5);
        for (SparseMatrix::InnerIterator it(sys.matrix, row); it; ++it)
          if (it.col() != row) { EXPECT_NEAR(it.value(), -c, 1e-15); }
      }
    }
    EXPECT_EQ(bulk, 1);
  }
}

TEST(ApplyViscosity, UniformVelocityConsistentWithTheWallsIsUnchangedWithFreeSlip) {
  // Free-slip walls and free (air) neighbours leave a uniform field in the null space of the
  // operator, as long as it does not contradict a Dirichlet (closed) face: the tangential
  // component next to a wall is free, the normal one must be 0 there. Two slabs:
  //   - on the floor, away from the side walls, moving (u, 0) along the floor;
  //   - spanning the side walls, away from floor and ceiling, moving (0, v) along the walls.
  // The result equals the input to the solver tolerance (1e-12 relative -> 1e-10 absolute).
  const MacGrid grid(kUnit, 32, 32);
  const SolidGeometry solids = build_solid_geometry(grid, {});
  struct Case {
    CellField phi;
    Vec2 velocity;
  };
  const Case cases[] = {{block_phi(grid, 6, 25, 0, 11), Vec2(1.7, 0.0)},
                        {block_phi(grid, 0, 31, 9, 20), Vec2(0.0, -2.3)}};
  for (const Case& k : cases) {
    SCOPED_TRACE(k.velocity.transpose());
    FaceField u(grid.num_faces());
    for (FaceId f = 0; f < grid.num_faces(); ++f)
      u[f] = solids.face_fluid_fraction[f] > 0.0 ? k.velocity[axis_index(grid.face_axis(f))] : 0.0;
    const FaceField before = u;
    auto s = solver(1e-12);
    const SolveReport report = apply_viscosity(
        grid, solids, k.phi, 0.05, {.viscosity = 20.0, .density = 1000.0, .no_slip_walls = false},
        *s, u);
    EXPECT_TRUE(report.converged);
    EXPECT_LE((u - before).lpNorm<Eigen::Infinity>(), 1e-10);
  }
  // The same floor slab with no-slip walls does slow down next to the floor (the check above
  // is not vacuous): the bottom row of x-faces loses speed.
  FaceField u(grid.num_faces());
  for (FaceId f = 0; f < grid.num_faces(); ++f)
    u[f] = solids.face_fluid_fraction[f] > 0.0 && grid.face_axis(f) == Axis::kX ? 1.7 : 0.0;
  auto s = solver(1e-12);
  apply_viscosity(grid, solids, cases[0].phi, 0.05,
                  {.viscosity = 20.0, .density = 1000.0, .no_slip_walls = true}, *s, u);
  EXPECT_LT(u[grid.x_face(15, 0)], 1.7 - 1e-3);
}

// A moving collider holds the faces beside it at its own velocity, not at rest. Two rigid
// motions the operator must leave alone, each with the fluid moving as the solid does:
//   - a box translating at (0.3, 0.1) inside a slab of fluid clear of the domain walls: the
//     uniform field is unchanged by the whole step (free neighbours in air, the box's Dirichlet
//     values equal to the field);
//   - a disc turning at 2 rad/s in a full box, the fluid in the same rigid rotation: the field is
//     linear, so every row whose neighbours are unknowns or closed by the disc (not by a domain
//     wall, which is at rest) has A u = b to round-off, the disc's wall points (theta) included.
// With the collider treated as at rest (the right-hand side without the solid's velocity) the
// faces next to the box lost up to 56% of their speed in one step.
TEST(ApplyViscosity, AMovingColliderDragsTheFacesBesideItAtItsOwnVelocity) {
  const MacGrid grid(kUnit, 32, 32);
  {
    SCOPED_TRACE("translating box");
    Collider box{
        .shape = Shape::box(Vec2(0.4, 0.4), Vec2(0.6, 0.57)), .motion = {}, .material = {}};
    box.motion.velocity = Vec2(0.3, 0.1);
    const SolidGeometry solids = build_solid_geometry(grid, {box}, WallMaterials{}, 0.0);
    const CellField phi = block_phi(grid, 5, 26, 5, 26);
    FaceField u = FaceField::Zero(grid.num_faces());
    for (FaceId f = 0; f < grid.num_faces(); ++f)
      if (solids.face_fluid_fraction[f] > 0.0)
        u[f] = box.motion.velocity[axis_index(grid.face_axis(f))];
    const FaceField before = u;
    auto s = solver(1e-13);
    const SolveReport report = apply_viscosity(
        grid, solids, phi, 0.05, {.viscosity = 1.0, .density = 1000.0}, *s, u);
    EXPECT_TRUE(report.converged);
    EXPECT_LE((u - before).lpNorm<Eigen::Infinity>(), 1e-10);
  }
  {
    SCOPED_TRACE("turning disc");
    const Vec2 centre(0.48, 0.53);
    const double omega = 2.0;
    Collider disc{.shape = Shape::circle(centre, 0.17), .motion = {}, .material = {}};
    disc.motion.angular_velocity = omega;
    disc.motion.rotation_center = centre;
    const SolidGeometry solids = build_solid_geometry(grid, {disc}, WallMaterials{}, 0.0);
    const CellField phi = CellField::Constant(grid.num_cells(), -1.0);
    auto rigid = [&](const Vec2& x) {
      return Vec2(-omega * (x.y() - centre.y()), omega * (x.x() - centre.x()));
    };
    FaceField u = FaceField::Zero(grid.num_faces());
    for (FaceId f = 0; f < grid.num_faces(); ++f)
      if (solids.face_fluid_fraction[f] > 0.0)
        u[f] = rigid(grid.face_center(f))[axis_index(grid.face_axis(f))];
    const ViscositySystem sys = assemble_viscosity_system(
        grid, solids, phi, u, 0.05, {.viscosity = 1.0, .density = 1000.0});
    Eigen::VectorXd x(sys.row_face.size());
    for (std::size_t r = 0; r < sys.row_face.size(); ++r) x[r] = u[sys.row_face[r]];
    const Eigen::VectorXd residual = sys.matrix * x - sys.rhs;
    std::vector<char> is_row(grid.num_faces(), 0);
    for (FaceId f : sys.row_face) is_row[f] = 1;
    int checked = 0, beside_disc = 0;
    double worst = 0.0;
    for (std::size_t r = 0; r < sys.row_face.size(); ++r) {
      const FaceId f = sys.row_face[r];
      const auto [i, j] = grid.face_ij(f);
      const bool x_face = grid.face_axis(f) == Axis::kX;
      if ((x_face && (j == 0 || j == 31)) || (!x_face && (i == 0 || i == 31))) continue;
      bool clean = true, disc_neighbour = false;
      for (FaceId nb : grid.face_neighbors(f)) {
        if (is_row[nb]) continue;
        const bool closed_by_disc = solids.face_fluid_fraction[nb] <= 0.0 &&
                                    solids.collider_distance(grid.face_center(nb)) < 0.0;
        clean = clean && closed_by_disc;
        disc_neighbour = disc_neighbour || closed_by_disc;
      }
      if (!clean) continue;
      ++checked;
      beside_disc += disc_neighbour;
      worst = std::max(worst, std::abs(residual[static_cast<Eigen::Index>(r)]));
    }
    EXPECT_GT(checked, 1000);
    EXPECT_GT(beside_disc, 50);
    EXPECT_LE(worst, 1e-12);
  }
}

TEST(ApplyViscosity, SinusoidalShearDecaysByTheDiscreteBackwardEulerFactor) {
  // Liquid fills the full height H = 1 in a band of columns away from the side walls (air on
  // both sides: zero normal derivative, so x does not couple). u = sin(pi y / H) on the x-faces,
  // y at the face centres (j + 1/2) h, no-slip floor and ceiling (ghost -u at half a cell). That
  // is an exact eigenvector of the discrete operator (sin vanishes on the walls, odd about them),
  // eigenvalue -(4 / h^2) sin^2(k h / 2), k = pi / H, so one backward-Euler step multiplies it by
  //   1 / (1 + dt nu (4 / h^2) sin^2(k h / 2))       (to 1e-6 relative; continuous: exp(-nu k^2 dt)).
  const Index n = 32;
  const MacGrid grid(kUnit, n, n);
  const SolidGeometry solids = build_solid_geometry(grid, {});
  const CellField phi = block_phi(grid, 8, 23, 0, n - 1);
  const double h = 1.0 / n, H = 1.0, k = M_PI / H;
  const double mu = 50.0, rho = 1000.0, dt = 2.0, nu = mu / rho;  // nu dt = 0.1
  FaceField u = FaceField::Zero(grid.num_faces());
  for (Index j = 0; j < n; ++j)
    for (Index i = 0; i <= n; ++i) u[grid.x_face(i, j)] = std::sin(k * (j + 0.5) * h);
  const FaceField before = u;
  auto s = solver(1e-13);
  const SolveReport report = apply_viscosity(
      grid, solids, phi, dt, {.viscosity = mu, .density = rho, .no_slip_walls = true}, *s, u);
  ASSERT_TRUE(report.converged);
  const double s2 = std::sin(k * h / 2.0);
  const double factor = 1.0 / (1.0 + dt * nu * 4.0 / (h * h) * s2 * s2);
  EXPECT_NEAR(factor, 1.0 / (1.0 + dt * nu * k * k), 1e-3);  // close to the continuum rate
  for (Index j = 0; j < n; ++j)
    for (Index i = 8; i <= 24; ++i) {  // the unknown x-faces of the band
      const FaceId f = grid.x_face(i, j);
      EXPECT_NEAR(u[f] / before[f], factor, 1e-6) << i << " " << j;
    }
  for (FaceId f = grid.num_x_faces(); f < grid.num_faces(); ++f) EXPECT_NEAR(u[f], 0.0, 1e-12);
}

// Stokes' first problem on a grid: liquid at rest beside one no-slip wall (the wall's own slip
// condition, not no_slip_walls) set moving at U = 1 along it. The exact answer is Rayleigh's
// layer
//   u(d, t) = U erf(d / (2 sqrt(nu t))),   d the distance from the wall,
// the wall's stress mu U / sqrt(pi nu t). The liquid is a band clear of the two walls across the
// flow (air beside it: no coupling along the flow) reaching the free-slip wall opposite, far
// beyond the layer. Each step is the step's viscosity stage and then its boundary stage:
//   kAsTheStepRuns: the wall's material in both, apply_friction told the fluid is viscous;
//   kHeldFirstRow: the treatment before the fifteenth session, the viscosity solve with the wall
//   free-slip and the first row of tangential faces held at rest.
// Returns the largest |u - exact| / U over the band's tangential faces after `steps` steps.
enum class WallTreatment { kAsTheStepRuns, kHeldFirstRow };
double rayleigh_layer_error(int wall, Index n, int steps, WallTreatment treatment) {
  const double length = 1.0, t_end = 2.5, nu = 1e-3;  // 2 sqrt(nu t_end) = 0.1
  const bool along_x = wall == kWallBottom || wall == kWallTop;  // flow along x: x-faces
  const Index across = 8;  // cells across the flow: air, liquid, air
  const double h = length / static_cast<double>(n);
  const Index nx = along_x ? across : n, ny = along_x ? n : across;
  const MacGrid grid(Box2{Vec2(0.0, 0.0), Vec2(nx * h, ny * h)}, nx, ny);
  WallMaterials walls;
  walls[wall].slip = SlipCondition::kNo;
  const SolidGeometry solids = build_solid_geometry(grid, std::vector<Collider>{}, walls, 0.0);
  const SolidGeometry free_walls =
      build_solid_geometry(grid, std::vector<Collider>{}, WallMaterials{}, 0.0);
  const CellField phi = along_x ? block_phi(grid, 2, nx - 3, 0, ny - 1)
                                : block_phi(grid, 0, nx - 1, 2, ny - 3);
  // The band's tangential faces and their distance from the wall.
  std::vector<std::pair<FaceId, double>> band;
  for (Index k = 0; k < n; ++k)
    for (Index m = 2; m <= across - 2; ++m) {
      const double d = (wall == kWallBottom || wall == kWallLeft ? k + 0.5 : n - k - 0.5) * h;
      band.push_back({along_x ? grid.x_face(m, k) : grid.y_face(k, m), d});
    }
  FaceField u = FaceField::Zero(grid.num_faces());
  for (const auto& [f, d] : band) u[f] = 1.0;
  auto s = solver(1e-12);
  const bool held = treatment == WallTreatment::kHeldFirstRow;
  const double dt = t_end / steps;
  for (int k = 0; k < steps; ++k) {
    const SolveReport report =
        apply_viscosity(grid, held ? free_walls : solids, phi, dt,
                        {.viscosity = nu * 1000.0, .density = 1000.0}, *s, u);
    if (!report.converged) ADD_FAILURE() << "step " << k;
    apply_friction(grid, solids, 0.0, /*viscous=*/!held, u);
  }
  double worst = 0.0;
  for (const auto& [f, d] : band)
    worst = std::max(worst, std::abs(u[f] - std::erf(d / (2.0 * std::sqrt(nu * t_end)))));
  return worst;
}

TEST(ApplyViscosity, ANoSlipWallGrowsRayleighsLayerAtSecondOrderOnEachWall) {
  // The wall sits on the wall itself (ghost value -u half a cell beyond the first face), so the
  // profile converges at second order in h: on the floor, measured 0.0135, 0.0033, 0.00086 at 32,
  // 64, 128 cells (backward Euler's own error, first order in dt, is below 1e-4 at 2000 steps:
  // 0.0035 at 500, 0.0032 at 8000 steps, 64 cells). The four walls are the same problem turned.
  for (int wall : {kWallLeft, kWallRight, kWallBottom, kWallTop}) {
    SCOPED_TRACE(wall);
    const double coarse = rayleigh_layer_error(wall, 32, 2000, WallTreatment::kAsTheStepRuns);
    const double fine = rayleigh_layer_error(wall, 64, 2000, WallTreatment::kAsTheStepRuns);
    EXPECT_LT(coarse, 0.02);
    EXPECT_LT(fine, 0.005);
    EXPECT_GT(std::log2(coarse / fine), 1.8) << coarse << " " << fine;
  }
  // Before the fifteenth session the first row of faces was held at rest and the viscosity solve
  // saw a free-slip wall: the wall half a cell into the liquid, an error of about
  // (h / 2) U / sqrt(pi nu t) = 0.18 U at 32 cells, first order.
  const double held = rayleigh_layer_error(kWallBottom, 32, 2000, WallTreatment::kHeldFirstRow);
  EXPECT_GT(held, 0.1) << held;
}

TEST(ApplyViscosity, ZeroViscosityBuildsNothingAndLeavesTheFieldBitwiseUntouched) {
  const MacGrid grid(kUnit, 16, 16);
  const SolidGeometry solids = build_solid_geometry(grid, {});
  const CellField phi = block_phi(grid, 0, 15, 0, 7);
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> v(-1.0, 1.0);
  FaceField u(grid.num_faces());
  for (FaceId f = 0; f < grid.num_faces(); ++f) u[f] = v(rng);
  const FaceField before = u;
  auto s = solver(1e-8);
  const SolveReport report =
      apply_viscosity(grid, solids, phi, 0.1, {.viscosity = 0.0, .density = 1000.0}, *s, u);
  EXPECT_EQ(report.iterations, 0);
  EXPECT_TRUE(report.converged);
  EXPECT_EQ(report.residual, 0.0);
  EXPECT_EQ(std::memcmp(u.data(), before.data(), sizeof(double) * u.size()), 0);
}

}  // namespace
}  // namespace tide
