#include "apps/bench_solvers.h"

#include <cstdio>
#include <filesystem>
#include <ostream>
#include <random>

#include "apps/scene_config.h"
#include "apps/simulation.h"
#include "core/error.h"
#include "core/parallel.h"
#include "grids/mac_grid.h"
#include "solvers/linear_solver_registry.h"
#include "solvers/pressure_projection.h"

namespace tide {
namespace {

// A pressure system with what its layout views.
struct BenchSystem {
  std::unique_ptr<MacGrid> grid;
  SolidGeometry solids;
  PressureSystem system;
};

// The dam break (configs/dam_break.yaml) at t = 0.5 s, its surge half-way across: the liquid
// level set and velocity of the 200^2 run, interpolated onto an n x n grid (bilinear, cell
// centres and faces), plus one substep of gravity; the pressure system of that state.
BenchSystem dam_break_system(const Simulation& sim, Index n) {
  BenchSystem s;
  const Grid& coarse = sim.grid();
  s.grid = std::make_unique<MacGrid>(coarse.domain(), n, n);
  s.solids = build_solid_geometry(*s.grid, sim.solids().colliders);
  CellField phi(s.grid->num_cells());
  for (CellId c = 0; c < s.grid->num_cells(); ++c)
    phi[c] = coarse.cell_stencil(s.grid->cell_center(c)).apply(sim.state().liquid_phi);
  const double dt = 0.25 * s.grid->min_cell_size() / 2.0;  // a CFL-sized step at ~2 m/s
  FaceField u(s.grid->num_faces());
  for (FaceId f = 0; f < s.grid->num_faces(); ++f) {
    const Axis axis = s.grid->face_axis(f);
    u[f] = coarse.face_stencil(axis, s.grid->face_center(f)).apply(sim.state().face_velocity) +
           dt * sim.config().step.gravity[axis_index(axis)];
  }
  s.system = assemble_pressure_system(*s.grid, s.solids, phi, u, dt,
                                      ProjectionParams{.density = sim.config().step.density});
  return s;
}

// A 2 m x 2 m tank full to 95% of its height (free surface at the top), the right-hand side of
// a random velocity field (every frequency present).
BenchSystem full_tank_system(Index n) {
  BenchSystem s;
  s.grid = std::make_unique<MacGrid>(Box2{Vec2(0.0, 0.0), Vec2(2.0, 2.0)}, n, n);
  s.solids = build_solid_geometry(*s.grid, {});
  CellField phi(s.grid->num_cells());
  for (CellId c = 0; c < s.grid->num_cells(); ++c) phi[c] = s.grid->cell_center(c).y() - 1.9;
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> v(-1.0, 1.0);
  FaceField u(s.grid->num_faces());
  for (FaceId f = 0; f < s.grid->num_faces(); ++f) u[f] = v(rng);
  s.system = assemble_pressure_system(*s.grid, s.solids, phi, u, 0.01,
                                      ProjectionParams{.density = 1000.0});
  return s;
}

void bench_system(const std::string& scene, Index n, const BenchSystem& s,
                  const BenchSolversOptions& options, std::ostream& out) {
  const SystemLayout layout = pressure_layout(*s.grid, s.solids, s.system);
  std::vector<std::string> names = options.solvers;
  if (names.empty())
    for (std::string_view name : linear_solver_names()) names.emplace_back(name);
  for (const std::string& name : names) {
    const LinearSolverConfig config{.name = name, .tolerance = options.tolerance,
                                    .max_iterations = options.max_iterations};
    auto solver = make_linear_solver(config);
    // Twice on the same solver: the first call pays what a new sparsity pattern costs (CHOLMOD's
    // symbolic analysis; first-touch of mgpcg's and mic0's work arrays), the second is the steady
    // state of a simulation whose solver persists (and, for CHOLMOD, an unchanged pattern).
    Eigen::VectorXd x = Eigen::VectorXd::Zero(s.system.rhs.size());
    const SolveReport first = solver->solve(s.system.matrix, layout, s.system.rhs, x);
    x.setZero();
    const SolveReport r = solver->solve(s.system.matrix, layout, s.system.rhs, x);
    char line[256];
    std::snprintf(line, sizeof(line), "%-10s %5d^2 %9d  %-8s %6d %12.2f %10.2f %10.2f %10.2f %9.2e%s\n",
                  scene.c_str(), n, static_cast<int>(s.system.rhs.size()), name.c_str(),
                  r.iterations, first.setup_ms, r.setup_ms, r.solve_ms, r.setup_ms + r.solve_ms,
                  r.residual, r.converged && first.converged ? "" : "  NOT CONVERGED");
    out << line << std::flush;
  }
}

}  // namespace

void run_bench_solvers(const BenchSolversOptions& options, std::ostream& out) {
  ThreadLimit limit(options.threads);
  const std::string scene = options.source_dir + "/configs/dam_break.yaml";
  if (!std::filesystem::exists(scene))
    throw InputError("--source " + options.source_dir + ": no configs/dam_break.yaml there (run "
                     "tide bench-solvers from the repository root, or pass --source with the "
                     "repository's path)");
  Simulation dam_break(load_scene_config(scene));
  for (int f = 0; f < 30; ++f) dam_break.advance_frame();
  out << "pressure systems, relative tolerance " << options.tolerance << ", zero initial guess; "
      << "times in ms of a repeated solve (first_setup: the first call's setup)\n";
  out << "scene        size  unknowns  solver    iters  first_setup   setup_ms   solve_ms   "
         "total_ms  residual\n";
  for (Index n : options.sizes) {
    bench_system("dam_break", n, dam_break_system(dam_break, n), options, out);
    bench_system("full_tank", n, full_tank_system(n), options, out);
  }
}

}  // namespace tide
