#include "apps/simulation.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "core/error.h"
#include "core/parallel.h"
#include "core/particle_seeding.h"
#include "core/timer.h"
#include "grids/grid_factory.h"
#include "solvers/linear_solver_registry.h"
#include "solvers/active_fields.h"
#include "solvers/density_correction.h"
#include "solvers/finite_check.h"
#include "solvers/substep.h"
#include "solvers/surface_curvature.h"
#include "transfer/particle_bins.h"

namespace tide {

namespace {

// A number in an error message, to three digits ("1e-09", not std::to_string's "0.000000").
std::string format_number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", v);
  return text;
}

}  // namespace

Simulation::Simulation(const SceneConfig& config) : config_(config) {
  grid_ = make_grid(config_.grid);
  // Touch the grid once so a grid type that cannot simulate yet fails here, before any work.
  (void)grid_->num_cells();
  // Likewise a stage the scene needs that this grid type does not have yet.
  if (config_.step.surface_tension > 0.0) {
    try {
      require_surface_curvature_grid(*grid_);
    } catch (const NotImplementedError& e) {
      throw NotImplementedError(std::string("surface tension (fluid.surface_tension > 0): ") +
                                e.what());
    }
  }
  solids_ = build_solid_geometry(*grid_, config_.colliders, config_.walls, 0.0);
  moving_solids_ = any_collider_moves(config_.colliders);
  make_solvers();
  const Vec2 h = grid_->domain().size().cwiseQuotient(
      Vec2(config_.grid.resolution[0], config_.grid.resolution[1]));
  seed_particles(grid_->domain(), h, config_.fluid_regions, solids_.colliders, config_.particles,
                 state_.particles);
  // C_p from the start under APIC, so a checkpoint's state fits a fresh simulation of the scene.
  state_.particles.set_affine_enabled(carries_affine(config_.step.transfer));
  state_.particles.shrink_to_fit();
  particle_mass_ = config_.step.density * h.x() * h.y() / config_.particles.per_cell;
  state_.cell_pressure.setZero(grid_->num_cells());
  state_.face_velocity.setZero(grid_->num_faces());
  bin_particles(*grid_, state_.particles, state_.bins);
  state_.cfl_speed = max_particle_velocity_component(state_.particles);
}

void Simulation::make_solvers() {
  pressure_solver_ = make_linear_solver(config_.step.pressure_solver);
  viscosity_solver_ = make_linear_solver(config_.step.viscosity_solver);
  extrapolation_layers_ =
      extrapolation_layers_used(config_.step.extrapolation_layers, config_.time.cfl);
  // The density correction is a correction, not a constraint: a loose tolerance is enough.
  LinearSolverConfig density_solver = config_.step.pressure_solver;
  density_solver.tolerance = std::max(density_solver.tolerance, 1e-2);
  density_solver.on_nonconvergence = NonConvergencePolicy::kWarn;
  density_solver_ = make_linear_solver(density_solver);
  // A solver that cannot work on this grid type is refused now, not at its first solve (after
  // frame 0 is written). The density correction's solver is the pressure solver's method.
  require_solver_for_grid(*pressure_solver_, *grid_);
  if (config_.step.viscosity > 0.0) require_solver_for_grid(*viscosity_solver_, *grid_);
}

void Simulation::set_parameters(const StepParams& step, const TimeParams& time) {
  // Refused settings (a solver this grid cannot use) leave the simulation as it was.
  const StepParams old_step = config_.step;
  const TimeParams old_time = config_.time;
  config_.step = step;
  config_.time = time;
  // The fields' background may change with them (the level set's far value follows the
  // surface's radius): the next substep resets them whole.
  forget_active_region(state_);
  try {
    make_solvers();
  } catch (...) {
    config_.step = old_step;
    config_.time = old_time;
    make_solvers();
    throw;
  }
}

FrameReport Simulation::advance_frame() {
  FrameReport report;
  Stopwatch wall;
  ++frame_;
  report.frame = frame_;
  const double frame_dt = 1.0 / config_.time.fps;
  const double frame_end = frame_ * frame_dt;
  const double h = grid_->min_cell_size();
  StepSolvers solvers{*pressure_solver_, *viscosity_solver_};
  // The frame's loops go to a spinning team rather than one oneTBB task set per loop: at the
  // seed's sizes a loop is 10-300 us, too short for task hand-offs (core/fork_join_team.h).
  const TeamRegion team;
  // particles (every array) and bins: sorted by cell, so the frame's transfers stream them
  // (timed with the transfer to the grid, whose reads it speeds up)
  if (config_.sort_particles) {
    Stopwatch clock;
    sort_particles_by_cell(*grid_, state_.particles, state_.bins);
    report.stage_ms[static_cast<int>(Stage::kTransferToGrid)] += clock.elapsed_ms();
  }
  while (state_.time < frame_end * (1.0 - 1e-12)) {
    if (report.substeps >= config_.time.max_substeps)
      throw SimulationError("frame " + std::to_string(frame_) + ", substep " +
                            std::to_string(report.substeps + 1) +
                            ": stage time step: more than time.max_substeps = " +
                            std::to_string(config_.time.max_substeps) +
                            " substeps in the frame (raise time.max_substeps or time.cfl)");
    // A moving solid sets the pace too: it should not cross more than cfl cells per substep,
    // at the fastest it moves between now and the frame's end (the substep ends by then; at its
    // speed now alone, an oscillation starting at rest at a turning point crossed five cells in
    // one substep). The solids are where the last substep placed them, at this very time; only
    // a restored checkpoint's (built at t = 0 with the scene) are placed again here, so that a
    // resumed run paces its first substep as the uninterrupted one does.
    if (moving_solids_ && solids_.time != state_.time)
      solids_ = build_solid_geometry(*grid_, config_.colliders, config_.walls, state_.time);
    double speed = state_.cfl_speed;
    if (moving_solids_) {
      std::vector<RigidSpeedBound> bounds;
      for (const Collider& c : config_.colliders)
        bounds.push_back(collider_speed_bound(c.motion, state_.time, frame_end));
      speed = std::max(speed, solids_.max_solid_speed(*grid_, bounds));
    }
    // So does a source: the particles in it take its velocity during the substep, before any
    // grid velocity has seen them (a 10 m/s jet into an empty box otherwise made a first substep
    // of a whole frame, 8 cells, and its owed volume overflowed the source's capacity).
    for (const FluidSource& source : config_.step.sources.sources)
      speed = std::max(speed, source.velocity.cwiseAbs().maxCoeff());
    // With advection-reflection a substep is two half steps, each within the CFL limit (and
    // with surface tension within the capillary one, solvers/substep.h).
    const double cfl_dt = stable_time_step(speed, config_.time.cfl, h, frame_dt, config_.step) *
                          (config_.step.advection_reflection ? 2.0 : 1.0);
    const double dt = next_substep(frame_end - state_.time, cfl_dt);
    // Moving colliders where they are at the end of the substep: the projection makes the
    // fluid's normal velocity theirs, and advected particles are kept out of them there. The
    // end as the time will read after the substep (the frame end itself for the last one, to
    // which the snap below rounds the sum).
    double t_end = state_.time + dt;
    if (frame_end - t_end < 1e-12 * frame_end) t_end = frame_end;
    if (moving_solids_)
      solids_ = build_solid_geometry(*grid_, config_.colliders, config_.walls, t_end);
    ++report.substeps;
    const std::string where =
        "frame " + std::to_string(frame_) + ", substep " + std::to_string(report.substeps);
    StepStats step;
    try {
      step = flip_step(*grid_, solids_, config_.step, extrapolation_layers_, dt, solvers, state_);
    } catch (const SimulationError& e) {
      throw SimulationError(where + ": " + e.what());
    }
    if (frame_end - state_.time < 1e-12 * frame_end) state_.time = frame_end;

    for (int k = 0; k < static_cast<int>(Stage::kCount); ++k) report.stage_ms[k] += step.stage_ms[k];
    const SolveReport& ps = step.projection.solve;
    report.pressure_iterations += ps.iterations;
    report.pressure_residual = std::max(report.pressure_residual, ps.residual);
    report.pressure_setup_ms += ps.setup_ms;
    report.pressure_solve_ms += ps.solve_ms;
    report.divergence_max = std::max(report.divergence_max, step.projection.divergence_max);
    report.pressure_unknowns = step.projection.unknowns;
    report.viscosity_iterations += step.viscosity.iterations;
    report.viscosity_residual = std::max(report.viscosity_residual, step.viscosity.residual);
    report.viscosity_setup_ms += step.viscosity.setup_ms;
    report.viscosity_solve_ms += step.viscosity.solve_ms;
    report.particles_emitted += step.sources.emitted;
    report.particles_drained += step.sources.drained;
    if (step.sources.budget_reached_now)
      report.warnings.push_back(
          where + ": particle budget reached (particles.max_count = " +
          std::to_string(config_.step.sources.max_particles) +
          "); sources emit no more until drains make room");

    // Checks after the step, naming the first stage whose output is wrong.
    if (!std::isfinite(ps.residual) || !std::isfinite(step.projection.divergence_max))
      throw SimulationError(where + ": stage pressure: non-finite pressure solve (residual " +
                            format_number(ps.residual) + ", largest divergence " +
                            format_number(step.projection.divergence_max) + ")");
    if (!std::isfinite(step.viscosity.residual))
      throw SimulationError(where + ": stage viscosity: non-finite viscosity solve");
    auto check_convergence = [&](const SolveReport& r, const LinearSolverConfig& c,
                                 const char* system, bool& converged_flag) {
      if (r.converged) return;
      converged_flag = false;
      const std::string msg = where + ": stage " + system + ": " + system +
                              " solve did not converge (" + std::to_string(r.iterations) +
                              " iterations, relative residual " + format_number(r.residual) +
                              " > tolerance " + format_number(c.tolerance) + ")";
      if (c.on_nonconvergence == NonConvergencePolicy::kFail) throw SimulationError(msg);
      report.warnings.push_back(msg);
    };
    check_convergence(ps, config_.step.pressure_solver, "pressure", report.pressure_converged);
    check_convergence(step.viscosity, config_.step.viscosity_solver, "viscosity",
                      report.viscosity_converged);
  }
  // Once per frame: particles back to the rest density (positions only).
  if (config_.step.density_correction > 0.0) {
    const std::string after =
        "frame " + std::to_string(frame_) + ", after substep " + std::to_string(report.substeps);
    const std::string stage(kStageNames[static_cast<int>(Stage::kDensityCorrection)]);
    Stopwatch clock;
    DensityCorrectionStats dc;
    try {
      dc = correct_particle_density(
          *grid_, solids_,
          DensityCorrectionParams{.strength = config_.step.density_correction,
                                  .rest_per_cell = static_cast<double>(config_.particles.per_cell),
                                  .min_surface_fraction = config_.step.min_surface_fraction,
                                  .surface = config_.step.surface,
                                  .whole_grid = config_.step.whole_grid},
          *density_solver_, state_);
    } catch (const SimulationError& e) {
      throw SimulationError(after + ": stage " + stage + ": " + e.what());
    }
    report.stage_ms[static_cast<int>(Stage::kDensityCorrection)] += clock.elapsed_ms();
    clock.restart();
    try {
      require_finite_on_particles(stage, "particle position", state_.particles.position,
                                  state_.particles.position);
    } catch (const SimulationError& e) {
      throw SimulationError(after + ": " + e.what());
    }
    report.stage_ms[static_cast<int>(Stage::kFiniteChecks)] += clock.elapsed_ms();
    report.density_correction_iterations = dc.solve.iterations;
    report.interior_density = dc.mean_interior_density;
    // The correction moves particles by up to half a cell: those it moved into a drain go now,
    // so that no particle is inside a drain at the end of a frame.
    if (!config_.step.sources.drains.empty()) {
      Stopwatch drain_clock;
      report.particles_drained +=
          drain_particles(config_.step.sources, state_.particles, state_.sources);
      report.stage_ms[static_cast<int>(Stage::kSources)] += drain_clock.elapsed_ms();
    }
  }
  report.time = state_.time;
  report.wall_ms = wall.elapsed_ms();
  return report;
}

void Simulation::restore(int frame, SimState state) {
  state_ = std::move(state);
  // Its fields are whatever the caller brings: the first substep resets them whole.
  forget_active_region(state_);
  frame_ = frame;
  bin_particles(*grid_, state_.particles, state_.bins);
  // Moving colliders where they are at the restored time (not at t = 0, where the scene's
  // construction put them): for pictures of this state, and the next substep's pace.
  if (moving_solids_)
    solids_ = build_solid_geometry(*grid_, config_.colliders, config_.walls, state_.time);
}

StateMeasures Simulation::measure() const {
  StateMeasures m;
  const Particles& p = state_.particles;
  const Vec2 g = config_.step.gravity;
  const Vec2 origin = grid_->domain().min;
  m.max_speed = max_particle_speed(p);
  m.kinetic_energy =
      0.5 * particle_mass_ * parallel_sum(p.size(), [&](std::size_t i) { return p.velocity[i].squaredNorm(); });
  m.potential_energy = particle_mass_ * parallel_sum(p.size(), [&](std::size_t i) {
                         return -g.dot(p.position[i] - origin);
                       });
  ParticleBins bins;
  bin_particles(*grid_, p, bins);
  double volume = 0.0;
  for (CellId c : bins.occupied) volume += grid_->cell_volume(c);
  m.fluid_volume = volume;
  return m;
}

}  // namespace tide
