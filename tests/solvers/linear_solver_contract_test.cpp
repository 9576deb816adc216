// The contract every registered linear solver keeps (style.md section 10): one suite,
// parameterised over linear_solver_names() x the systems below, so a newly registered solver runs
// all of it automatically.
//
// Systems (each with the SystemLayout its stage passes):
// - manufactured_pool: the fractional-weight Laplacian of a pool + drop with a circle collider
//   (Dirichlet free surface, Neumann walls and fractional collider), b = A x* for a smooth x*;
// - manufactured_plane: the continuous manufactured solution p = P0 n.(x0 - x) under a tilted
//   planar surface, which the ghost-fluid discretisation reproduces exactly (Gibou et al. 2002);
// - closed_box: a box full of fluid (all-Neumann, singular; one row pinned as the assembly does);
// - captured_pressure: the pressure system of a substep of configs/cylinder_obstacle.yaml
//   (free surface and a fractional circular collider), captured from the running scene;
// - captured_viscosity: the viscosity system of a substep of configs/dam_break_viscous.yaml with
//   a collider and no-slip walls, captured likewise;
// - stiff_viscosity: an assembled viscosity system with mu large (diagonal 1 + 4c, c ~ 50).
//
// What is asserted, for tolerance tol: converged; reported and true relative residual <= tol
// (true to 1% of tol: iterative solvers test a recurrence residual); and the error against a
// direct LDL^T reference within the bound any x with that residual satisfies,
// ||x - x_ref|| <= tol ||b|| / lambda_min (lambda_min by inverse iteration). Every solver within
// that bound of one reference means every pair agrees within twice it; the test
// AllSolversAgreePairwise checks the pairs directly too.

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <memory>
#include <random>
#include <string>

#include <Eigen/SparseCholesky>

#include "apps/simulation.h"
#include "apps/system_capture.h"
#include "core/error.h"
#include "core/parallel.h"
#include "grids/mac_grid.h"
#include "grids/solid_geometry.h"
#include "solvers/linear_solver_registry.h"
#include "solvers/pressure_projection.h"
#include "solvers/viscosity.h"
#include "solvers/solver_test_util.h"

namespace tide {
namespace {

using testing::phi_of;
using testing::pool_and_drop;
using testing::random_face_field;

constexpr double kTol = 1e-8;

// A system with everything its layout views.
struct ContractSystem {
  std::unique_ptr<Simulation> sim;  // owns grid and solids for captured systems
  std::unique_ptr<MacGrid> grid;    // or these, for assembled ones
  SolidGeometry solids;
  CapturedSystem system;
  std::optional<Eigen::VectorXd> exact;  // a known solution, where there is one
  const Grid& layout_grid() const { return sim ? sim->grid() : *grid; }
  const SolidGeometry& layout_solids() const { return sim ? sim->solids() : solids; }
  SystemLayout layout() const { return system.layout(layout_grid(), layout_solids()); }
};




void take_pressure_system(PressureSystem&& sys, ContractSystem& out) {
  out.system.location = UnknownLocation::kCells;
  out.system.matrix = std::move(sys.matrix);
  out.system.rhs = std::move(sys.rhs);
  out.system.row_element = std::move(sys.row_cell);
  out.system.pinned_rows = std::move(sys.pinned_rows);
}

std::unique_ptr<ContractSystem> assembled_on_grid(Index n, std::vector<Shape> colliders) {
  auto s = std::make_unique<ContractSystem>();
  s->grid = std::make_unique<MacGrid>(Box2{Vec2(0.0, 0.0), Vec2(1.0, 1.0)}, n, n);
  s->solids = build_solid_geometry(*s->grid, std::move(colliders));
  return s;
}

std::unique_ptr<ContractSystem> captured(const std::string& scene,
                                         const std::vector<std::string>& overrides, int frames,
                                         bool viscosity) {
  auto s = std::make_unique<ContractSystem>();
  s->sim = std::make_unique<Simulation>(
      load_scene_config(std::string(TIDE_SOURCE_DIR) + "/configs/" + scene + ".yaml", overrides));
  for (int f = 0; f < frames; ++f) s->sim->advance_frame();
  CapturedStep step = capture_next_substep(*s->sim);
  std::optional<CapturedSystem>& sys = viscosity ? step.viscosity : step.pressure;
  if (!sys) throw std::runtime_error("no system captured from " + scene);
  s->system = std::move(*sys);
  return s;
}

std::unique_ptr<ContractSystem> build_system(const std::string& name) {
  if (name == "manufactured_pool") {
    auto s = assembled_on_grid(48, {Shape::circle(Vec2(0.7, 0.2), 0.1)});
    const CellField phi = phi_of(*s->grid, pool_and_drop());
    take_pressure_system(assemble_fluid_laplacian(*s->grid, s->solids, phi, 0.01), *s);
    const Index n = static_cast<Index>(s->system.row_element.size());
    Eigen::VectorXd x(n);
    for (Index row = 0; row < n; ++row) {
      const Vec2 p = s->grid->cell_center(s->system.row_element[row]);
      x[row] = std::cos(3.0 * p.x()) * std::sin(2.0 * p.y() + 0.3) + 0.5 * p.x() * p.y();
    }
    s->system.rhs = s->system.matrix * x;
    s->exact = x;
    return s;
  }
  if (name == "manufactured_plane") {
    auto s = assembled_on_grid(48, {});
    const Vec2 normal = Vec2(0.3, 1.0).normalized();
    const Vec2 x0(0.5, 0.47);
    const double p0 = 9810.0, dt = 0.01, rho = 1000.0;
    CellField phi(s->grid->num_cells());
    for (CellId c = 0; c < s->grid->num_cells(); ++c)
      phi[c] = normal.dot(s->grid->cell_center(c) - x0);
    FaceField u(s->grid->num_faces());
    for (FaceId f = 0; f < s->grid->num_faces(); ++f)
      u[f] = -dt / rho * p0 * normal[axis_index(s->grid->face_axis(f))];
    take_pressure_system(assemble_pressure_system(*s->grid, s->solids, phi, u, dt,
                                                  ProjectionParams{.density = rho}),
                         *s);
    const Index n = static_cast<Index>(s->system.row_element.size());
    Eigen::VectorXd x(n);
    for (Index row = 0; row < n; ++row)
      x[row] = p0 * normal.dot(x0 - s->grid->cell_center(s->system.row_element[row]));
    s->exact = x;
    return s;
  }
  if (name == "closed_box") {
    auto s = assembled_on_grid(32, {});
    const CellField phi = CellField::Constant(s->grid->num_cells(), -1.0);
    take_pressure_system(assemble_pressure_system(*s->grid, s->solids, phi,
                                                  random_face_field(*s->grid, 3), 0.01,
                                                  ProjectionParams{.density = 1000.0}),
                         *s);
    return s;
  }
  if (name == "captured_pressure")
    // 40 frames: the surge has reached the cylinder.
    return captured("cylinder_obstacle", {"domain.resolution=[64,64]"}, 40, false);
  if (name == "captured_viscosity")
    return captured("dam_break_viscous",
                    {"domain.resolution=[64,64]", "boundary.friction=.inf",
                     "colliders=[{circle: {center: [0.9, 0.25], radius: 0.15}}]"},
                    30, true);
  if (name == "stiff_viscosity") {
    auto s = assembled_on_grid(40, {Shape::circle(Vec2(0.7, 0.2), 0.1)});
    const CellField phi = phi_of(*s->grid, pool_and_drop());
    // c = dt mu / (rho h^2) = 0.02 * 1600 / 1000 * 40^2 = 51 per neighbour.
    ViscositySystem v = assemble_viscosity_system(
        *s->grid, s->solids, phi, random_face_field(*s->grid, 7), 0.02,
        ViscosityParams{.viscosity = 1600.0, .density = 1000.0, .no_slip_walls = true});
    s->system.location = UnknownLocation::kFaces;
    s->system.matrix = std::move(v.matrix);
    s->system.rhs = std::move(v.rhs);
    s->system.row_element = std::move(v.row_face);
    return s;
  }
  throw std::runtime_error("unknown contract system " + name);
}

const ContractSystem& contract_system(const std::string& name) {
  static std::map<std::string, std::unique_ptr<ContractSystem>> cache;
  auto& slot = cache[name];
  if (!slot) slot = build_system(name);
  return *slot;
}

// The direct reference solution and 1 / lambda_min of A (inverse iteration on the LDL^T factor:
// the Rayleigh quotient of A^-1 converges to its largest eigenvalue from below; 80 steps take it
// to round-off on these systems, whose two smallest eigenvalues differ by a factor >= 1.5).
struct Reference {
  Eigen::VectorXd x;
  double inv_lambda_min = 0.0;
};

Reference reference(const SparseMatrix& a, const Eigen::VectorXd& b) {
  const Eigen::SparseMatrix<double> a_col = a;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(a_col);
  EXPECT_EQ(ldlt.info(), Eigen::Success);
  Reference r;
  r.x = ldlt.solve(b);
  Eigen::VectorXd v = Eigen::VectorXd::Ones(a.rows()).normalized();
  for (int it = 0; it < 80; ++it) {
    const Eigen::VectorXd w = ldlt.solve(v);
    r.inv_lambda_min = v.dot(w);
    v = w.normalized();
  }
  return r;
}

std::unique_ptr<LinearSolver> make(std::string_view name, double tol = kTol) {
  return make_linear_solver(LinearSolverConfig{
      .name = std::string(name), .tolerance = tol, .max_iterations = 5000});
}

const std::vector<std::string> kSystems{"manufactured_pool",  "manufactured_plane",
                                        "closed_box",         "captured_pressure",
                                        "captured_viscosity", "stiff_viscosity"};

class LinearSolverContract
    : public ::testing::TestWithParam<std::tuple<std::string_view, std::string>> {};

TEST_P(LinearSolverContract, ReachesTheToleranceAndTheReferenceSolution) {
  const auto& [solver_name, system_name] = GetParam();
  const ContractSystem& cs = contract_system(system_name);
  const CapturedSystem& sys = cs.system;
  const Index n = static_cast<Index>(sys.rhs.size());
  ASSERT_GT(n, 300);
  ASSERT_GT(sys.rhs.norm(), 0.0);
  if (system_name == "closed_box") {
    ASSERT_EQ(sys.pinned_rows.size(), 1u);
  }
  if (system_name == "captured_pressure") {
    // The captured system really has a free surface and fractional solid faces.
    const FaceField& w = cs.layout_solids().face_fluid_fraction;
    int fractional = 0;
    for (Index c : sys.row_element)
      for (const CellFace& cf : cs.layout_grid().cell_faces(c))
        fractional += w[cf.face] > 0.0 && w[cf.face] < 1.0;
    EXPECT_GT(fractional, 4);
    EXPECT_TRUE(sys.pinned_rows.empty());
  }
  const Reference ref = reference(sys.matrix, sys.rhs);
  if (cs.exact) {  // the reference is the manufactured solution
    ASSERT_LE((ref.x - *cs.exact).norm(), 1e-9 * cs.exact->norm());
  }

  auto solver = make(solver_name);
  EXPECT_EQ(solver->name(), solver_name);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
  const SolveReport report = solver->solve(sys.matrix, cs.layout(), sys.rhs, x);
  EXPECT_TRUE(report.converged);
  EXPECT_GE(report.iterations, 1);
  EXPECT_GE(report.setup_ms, 0.0);
  EXPECT_GT(report.solve_ms, 0.0);
  EXPECT_LE(report.residual, kTol);
  const double true_residual = (sys.rhs - sys.matrix * x).norm() / sys.rhs.norm();
  EXPECT_LE(true_residual, 1.01 * kTol);
  EXPECT_NEAR(report.residual, true_residual, 0.01 * kTol);
  const double bound = 1.01 * kTol * sys.rhs.norm() * ref.inv_lambda_min;
  EXPECT_LE((x - ref.x).norm(), bound) << "lambda_min " << 1.0 / ref.inv_lambda_min;
  if (cs.exact) {
    EXPECT_LE((x - *cs.exact).norm(), bound + 1e-9 * cs.exact->norm());
  }
  for (Index row : sys.pinned_rows) EXPECT_EQ(x[row], 0.0);
}

TEST_P(LinearSolverContract, ToleranceScaleAsksForMoreAndAZeroRightHandSideGivesZero) {
  const auto& [solver_name, system_name] = GetParam();
  const ContractSystem& cs = contract_system(system_name);
  const CapturedSystem& sys = cs.system;
  const Index n = static_cast<Index>(sys.rhs.size());
  auto solver = make(solver_name, 1e-4);
  // From a nonzero guess (warm start) and with tolerance_scale 1e-3: the tighter tolerance holds.
  Eigen::VectorXd x = Eigen::VectorXd::Constant(n, 0.1);
  for (Index row : sys.pinned_rows) x[row] = 0.0;
  const SolveReport report = solver->solve(sys.matrix, cs.layout(), sys.rhs, x, 1e-3);
  EXPECT_TRUE(report.converged);
  EXPECT_LE((sys.rhs - sys.matrix * x).norm(), 1.01e-7 * sys.rhs.norm());
  Eigen::VectorXd z = Eigen::VectorXd::Ones(n);
  const SolveReport zr = solver->solve(sys.matrix, cs.layout(), Eigen::VectorXd::Zero(n), z);
  EXPECT_TRUE(zr.converged);
  EXPECT_EQ(z.cwiseAbs().maxCoeff(), 0.0);
}

TEST_P(LinearSolverContract, GivesTheSameBitsAtOneAndTwoThreads) {
  const auto& [solver_name, system_name] = GetParam();
  const ContractSystem& cs = contract_system(system_name);
  const CapturedSystem& sys = cs.system;
  Eigen::VectorXd x1 = Eigen::VectorXd::Zero(sys.rhs.size()), x2 = x1;
  {
    ThreadLimit one(1);
    make(solver_name)->solve(sys.matrix, cs.layout(), sys.rhs, x1);
  }
  {
    ThreadLimit two(2);
    make(solver_name)->solve(sys.matrix, cs.layout(), sys.rhs, x2);
  }
  EXPECT_EQ((x1 - x2).cwiseAbs().maxCoeff(), 0.0);
}

INSTANTIATE_TEST_SUITE_P(
    AllSolvers, LinearSolverContract,
    ::testing::Combine(::testing::ValuesIn(linear_solver_names()), ::testing::ValuesIn(kSystems)),
    [](const auto& info) {
      return std::string(std::get<0>(info.param)) + "_" + std::get<1>(info.param);
    });

TEST(LinearSolverContractAll, AllSolversAgreePairwise) {
  // Directly, on the two captured systems: every pair within twice the error bound.
  for (const std::string& name : {std::string("captured_pressure"), std::string("captured_viscosity")}) {
    SCOPED_TRACE(name);
    const ContractSystem& cs = contract_system(name);
    const CapturedSystem& sys = cs.system;
    const Reference ref = reference(sys.matrix, sys.rhs);
    const double bound = 1.01 * kTol * sys.rhs.norm() * ref.inv_lambda_min;
    std::vector<std::pair<std::string_view, Eigen::VectorXd>> solutions;
    for (std::string_view solver_name : linear_solver_names()) {
      Eigen::VectorXd x = Eigen::VectorXd::Zero(sys.rhs.size());
      ASSERT_TRUE(make(solver_name)->solve(sys.matrix, cs.layout(), sys.rhs, x).converged);
      for (const auto& [other, y] : solutions)
        EXPECT_LE((x - y).norm(), 2.0 * bound) << solver_name << " vs " << other;
      solutions.emplace_back(solver_name, x);
    }
    EXPECT_EQ(solutions.size(), linear_solver_names().size());
  }
}

TEST(LinearSolverRegistry, UnknownNamesAndParametersAreInputErrorsListingTheValidOnes) {
  try {
    make_linear_solver(LinearSolverConfig{.name = "gauss_seidel"});
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    const std::string m = e.what();
    for (std::string_view name : linear_solver_names())
      EXPECT_NE(m.find(std::string(name)), std::string::npos) << m;
  }
  LinearSolverConfig bad{.name = "mic0"};
  bad.parameters["mic0.tunning"] = 0.9;
  try {
    make_linear_solver(bad);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("one of: tuning, safety, blocks"), std::string::npos)
        << e.what();
  }
  // Every declared parameter has a default inside its range and a meaning.
  for (std::string_view name : linear_solver_names())
    for (const SolverParameter& p : linear_solver_parameters(name)) {
      EXPECT_GE(p.default_value, p.min) << name << "." << p.name;
      EXPECT_LE(p.default_value, p.max) << name << "." << p.name;
      EXPECT_FALSE(p.meaning.empty()) << name << "." << p.name;
    }
}

}  // namespace
}  // namespace tide
