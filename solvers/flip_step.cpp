#include "solvers/flip_step.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "core/parallel.h"
#include "core/timer.h"
#include "solvers/active_fields.h"
#include "solvers/advection_reflection.h"
#include "solvers/body_force.h"
#include "solvers/extrapolation.h"
#include "solvers/finite_check.h"
#include "solvers/fluid_sources.h"
#include "solvers/liquid_level_set.h"
#include "solvers/solid_boundary.h"
#include "solvers/substep.h"
#include "solvers/surface_curvature.h"
#include "solvers/viscosity.h"
#include "solvers/wall_law.h"
#include "transfer/advect_particles.h"
#include "transfer/faces_to_particles.h"
#include "transfer/particles_to_faces.h"

namespace tide {

namespace {

// One advection-projection step of dt; with `reflect`, the particles receive the reflection of
// the projection instead (solvers/advection_reflection.h) and move through the projected field.
StepStats flip_substep(const Grid& grid, const SolidGeometry& solids, const StepParams& p,
                       int extrapolation_layers, double dt, bool reflect, StepSolvers solvers,
                       SimState& s) {
  StepStats stats;
  Stopwatch clock;
  auto lap = [&](Stage stage) {
    stats.stage_ms[static_cast<int>(stage)] += clock.elapsed_ms();
    clock.restart();
  };
  // After each stage, the arrays it wrote must be finite (solvers/finite_check.h); a stage that
  // is off (viscosity, friction) wrote nothing. The scans are timed apart from the stages (the
  // clock restarts after each).
  auto timed_check = [&](auto&& scan) {
    scan();
    stats.stage_ms[static_cast<int>(Stage::kFiniteChecks)] += clock.elapsed_ms();
    clock.restart();
  };
  auto name = [](Stage stage) { return kStageNames[static_cast<int>(stage)]; };
  // The stages below work on `region` (null: the whole grid), set after the bins.
  const ActiveRegion* region = nullptr;
  auto check_faces = [&](Stage stage, const char* field, const FaceField& values) {
    timed_check([&] {
      require_finite_on_faces(grid, name(stage), field, values, region, s.solid_faces_written);
    });
  };
  auto check_cells = [&](Stage stage, const char* field, const CellField& values) {
    timed_check([&] { require_finite_on_cells(grid, name(stage), field, values, region); });
  };
  auto check_particles = [&](Stage stage, const char* field, const std::vector<Vec2>& values) {
    timed_check([&] {
      require_finite_on_particles(name(stage), field, values, s.particles.position);
    });
  };
  // A stage whose linear solve fails (a solver's SimulationError) is named in the error.
  auto in_stage = [&](Stage stage, auto&& work) {
    try {
      work();
    } catch (const SimulationError& e) {
      throw SimulationError("stage " + std::string(name(stage)) + ": " + e.what());
    }
  };
  const double flip_ratio = uses_flip_ratio(p.transfer) ? p.flip_ratio : 0.0;
  const bool apic = p.transfer == TransferScheme::kApic;  // the grid-to-particle update's choice
  s.particles.set_affine_enabled(carries_affine(p.transfer));  // C_p only then (zero when new)

  // particles: source velocities set, new particles appended (only with sources)
  if (!p.sources.sources.empty()) {
    stats.sources = emit_from_sources(grid, solids, p.sources, dt, s.particles, s.sources);
    lap(Stage::kSources);
  }

  // particles (and their C_p under APIC) -> bins, region (the last one's fields back to their
  // background), face_velocity, face_weight, face_velocity_saved, liquid_phi. The region is the
  // cells within reach of every write of the substep (active_region_rings) but the boundary
  // stages' along solids (solvers/active_fields.h). After the bins, the faces'
  // velocities and the level set read only the particles and the bins, so at two threads they
  // run side by side, one per thread (core/parallel.h; the water drop's stage went from 1.81 to
  // 1.32 ms per substep; at 1,048,576 particles no difference was measurable).
  bin_particles(grid, s.particles, s.bins);
  if (p.whole_grid)
    forget_active_region(s);
  else
    region = enter_active_region(grid, solids, p.surface,
                                 active_region_rings(extrapolation_layers), RegionFields::kAll, s);
  parallel_invoke(
      [&] {
        particles_to_faces(grid, s.particles, s.bins, s.face_velocity, s.face_weight, region);
        // Faces no particle reached get the velocity of their neighbours (Batty's flip2d does
        // the same): the level set marks cells liquid up to r beyond the particles, and a 0
        // left on their faces would read as a velocity jump to the projection and brake a
        // moving blob. (Through local pointers: a byte store through the vector would reload
        // its data pointer every face.)
        s.face_valid.resize(grid.num_faces());
        const double* const weight = s.face_weight.data();
        std::uint8_t* const valid = s.face_valid.data();
        parallel_for_faces(grid, region, [=](FaceId f) { valid[f] = weight[f] > 0.0; });
        extrapolate_velocity(grid, extrapolation_layers, s.face_valid, s.face_velocity, region);
        if (flip_ratio > 0.0) {
          if (s.face_velocity_saved.size() != s.face_velocity.size() || region == nullptr) {
            s.face_velocity_saved = s.face_velocity;
          } else {
            double* const saved = s.face_velocity_saved.data();
            const double* const u = s.face_velocity.data();
            parallel_for_faces(grid, region, [=](FaceId f) { saved[f] = u[f]; });
          }
        }
      },
      [&] {
        liquid_level_set(grid, s.particles, s.bins, solids, p.surface, s.liquid_phi, region);
      });
  lap(Stage::kTransferToGrid);
  check_faces(Stage::kTransferToGrid, "face_velocity", s.face_velocity);
  check_cells(Stage::kTransferToGrid, "liquid_phi", s.liquid_phi);

  // face_velocity += dt g on every face next to a liquid cell (liquid_phi < 0)
  add_body_force(grid, p.gravity, dt, s.liquid_phi, s.face_velocity, region);
  lap(Stage::kForces);
  check_faces(Stage::kForces, "face_velocity", s.face_velocity);

  // face_velocity <- (I - dt nu L)^-1 face_velocity, only for a viscous fluid
  if (p.viscosity > 0.0)
    in_stage(Stage::kViscosity, [&] {
      stats.viscosity = apply_viscosity(
          grid, solids, s.liquid_phi, dt,
          ViscosityParams{.viscosity = p.viscosity, .density = p.density,
                          .no_slip_walls = std::isinf(p.friction),
                          .warm_start = p.viscosity_solver.warm_start},
          solvers.viscosity, s.face_velocity);
    });
  lap(Stage::kViscosity);
  if (p.viscosity > 0.0) check_faces(Stage::kViscosity, "face_velocity", s.face_velocity);

  // face_velocity: friction of the seed's Eq. (10) near walls and colliders; the wall stress of
  // the law of the wall beside walls that use it (reads liquid_phi)
  apply_friction(grid, solids, p.friction, p.viscosity > 0.0, s.face_velocity);
  const bool wall_law =
      apply_wall_law(grid, solids, p.viscosity / p.density, dt, s.liquid_phi, s.face_velocity);
  lap(Stage::kBoundary);
  if (p.friction > 0.0 || wall_law) check_faces(Stage::kBoundary, "face_velocity", s.face_velocity);

  // face_velocity_unprojected <- face_velocity (only in a reflecting half step)
  if (reflect) s.face_velocity_unprojected = s.face_velocity;

  // face_surface_pressure <- sigma kappa on the fluid-air faces (only with surface tension)
  const bool capillary = p.surface_tension > 0.0;
  if (capillary)
    laplace_pressure_on_faces(grid, s.liquid_phi, p.surface_tension, s.face_surface_pressure);

  // face_velocity <- divergence-free, the free surface at face_surface_pressure (or 0);
  // cell_pressure, face_valid
  in_stage(Stage::kPressure, [&] {
    stats.projection = project_pressure(
        grid, solids, s.liquid_phi, dt,
        ProjectionParams{.density = p.density,
                         .min_surface_fraction = p.min_surface_fraction,
                         .warm_start = p.pressure_solver.warm_start,
                         .face_surface_pressure = capillary ? &s.face_surface_pressure : nullptr,
                         .region = region,
                         .pressure_cells = region ? &s.pressure_cells : nullptr},
        solvers.pressure, s.face_velocity, s.cell_pressure, s.face_valid);
  });
  lap(Stage::kPressure);
  check_cells(Stage::kPressure, "cell_pressure", s.cell_pressure);
  check_faces(Stage::kPressure, "face_velocity", s.face_velocity);

  // face_velocity on faces near the fluid that are not valid; then solid faces constrained
  extrapolate_velocity(grid, extrapolation_layers, s.face_valid, s.face_velocity, region);
  constrain_solid_faces(grid, solids, s.face_velocity);
  lap(Stage::kExtrapolation);
  check_faces(Stage::kExtrapolation, "face_velocity", s.face_velocity);

  // face_velocity_reflected <- 2 face_velocity - face_velocity_unprojected (reflecting half)
  if (reflect)
    reflect_face_velocity(s.face_velocity_unprojected, s.face_velocity, s.face_velocity_reflected);
  const FaceField& to_particles = reflect ? s.face_velocity_reflected : s.face_velocity;

  // particles.velocity <- PIC/FLIP blend of to_particles (and face_velocity_saved);
  // under APIC particles.velocity and particles.affine <- to_particles and its gradient.
  // Without reflection to_particles is the field the particles move through: then
  // particle_grid_velocity <- face_velocity at each particle, advection's first stage.
  std::vector<Vec2>* grid_velocity = reflect ? nullptr : &s.particle_grid_velocity;
  if (apic)
    faces_to_particles_apic(grid, to_particles, s.particles, grid_velocity);
  else
    faces_to_particles(grid, to_particles,
                       flip_ratio > 0.0 ? s.face_velocity_saved : to_particles, flip_ratio,
                       s.particles, grid_velocity);
  lap(Stage::kTransferToParticles);
  check_particles(Stage::kTransferToParticles, "particle velocity", s.particles.velocity);

  // particles.position <- RK2 through face_velocity, kept in the domain and out of solids
  // (paths swept against the colliders, so none jumps through a thin one at a large CFL)
  if (solids.has_colliders()) s.start_positions = s.particles.position;
  if (reflect)
    advect_particles(grid, s.face_velocity, dt, s.particles);
  else
    advect_particles(grid, s.face_velocity, dt, s.particle_grid_velocity, s.particles);
  const double margin = 1e-3 * grid.min_cell_size();
  stats.particles_pushed_out_of_solids =
      solids.has_colliders()
          ? keep_particles_in_fluid_domain(grid, solids, margin, s.start_positions, s.particles)
          : keep_particles_in_fluid_domain(grid, solids, margin, s.particles);
  lap(Stage::kAdvection);
  check_particles(Stage::kAdvection, "particle position", s.particles.position);

  // particles inside drains removed (only with drains)
  if (!p.sources.drains.empty()) {
    stats.sources.drained = drain_particles(p.sources, s.particles, s.sources);
    lap(Stage::kSources);
  }

  s.cfl_speed = max_fluid_cell_velocity_component(grid, s.liquid_phi, s.face_velocity, region);
  s.time += dt;
  return stats;
}

void add_solve(SolveReport& total, const SolveReport& half) {
  total.converged = total.converged && half.converged;
  total.iterations += half.iterations;
  total.residual = std::max(total.residual, half.residual);
  total.setup_ms += half.setup_ms;
  total.solve_ms += half.solve_ms;
}

// The two halves' stats as one step's: times, iterations and counts summed, residuals and
// divergence the larger, the unknowns of the second (the state the step ends in).
StepStats combined(const StepStats& first, const StepStats& second) {
  StepStats total = second;
  for (std::size_t k = 0; k < total.stage_ms.size(); ++k) total.stage_ms[k] += first.stage_ms[k];
  add_solve(total.projection.solve, first.projection.solve);
  total.projection.divergence_max =
      std::max(total.projection.divergence_max, first.projection.divergence_max);
  add_solve(total.viscosity, first.viscosity);
  total.particles_pushed_out_of_solids += first.particles_pushed_out_of_solids;
  total.sources.emitted += first.sources.emitted;
  total.sources.drained += first.sources.drained;
  total.sources.budget_reached_now = total.sources.budget_reached_now || first.sources.budget_reached_now;
  return total;
}

}  // namespace

StepStats flip_step(const Grid& grid, const SolidGeometry& solids, const StepParams& p,
                    int extrapolation_layers, double dt, StepSolvers solvers, SimState& s) {
  if (!p.advection_reflection)
    return flip_substep(grid, solids, p, extrapolation_layers, dt, false, solvers, s);
  // [ZNT18]: a reflecting half step, then an ordinary one (solvers/advection_reflection.h).
  const StepStats first = flip_substep(grid, solids, p, extrapolation_layers, 0.5 * dt, true, solvers, s);
  const StepStats second = flip_substep(grid, solids, p, extrapolation_layers, 0.5 * dt, false, solvers, s);
  return combined(first, second);
}

}  // namespace tide
