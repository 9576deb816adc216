#include "solvers/substep.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "core/parallel.h"
#include "grids/grid_dispatch.h"

namespace tide {

double max_particle_speed(const Particles& particles) {
  return parallel_max(particles.size(), 0.0,
                      [&](std::size_t p) { return particles.velocity[p].norm(); });
}

double max_particle_velocity_component(const Particles& particles) {
  return parallel_max(particles.size(), 0.0,
                      [&](std::size_t p) { return particles.velocity[p].cwiseAbs().maxCoeff(); });
}

double max_fluid_cell_velocity_component(const Grid& grid, const CellField& liquid_phi,
                                         const FaceField& u, const ActiveRegion* region) {
  return with_concrete_grid(grid, [&](const auto& g) {
    return parallel_max(cell_count(g, region), 0.0, [&](std::size_t k) {
      const CellId c = cell_at(region, k);
      if (liquid_phi[c] >= 0.0) return 0.0;
      Vec2 sum = Vec2::Zero();
      for (const CellFace& cf : g.cell_faces(c))
        sum[axis_index(g.face_axis(cf.face))] += 0.5 * u[cf.face];
      return sum.cwiseAbs().maxCoeff();
    });
  });
}

double cfl_time_step(double v, double g, double cfl, double h, double max_dt) {
  const double reach = cfl * h;
  double dt;
  if (g > 0.0)  // positive root of g dt^2 + v dt - reach = 0, written to avoid cancellation
    dt = 2.0 * reach / (v + std::sqrt(v * v + 4.0 * g * reach));
  else
    dt = v > 0.0 ? reach / v : max_dt;
  return std::min(dt, max_dt);
}

double capillary_time_step(double rho, double sigma, double h) {
  if (!(sigma > 0.0)) return std::numeric_limits<double>::infinity();
  // Brackbill, Kothe & Zemach 1992: a capillary wave of wavelength 2 h crosses a cell.
  return std::sqrt(rho * h * h * h / (2.0 * std::numbers::pi * sigma));
}

double stable_time_step(double max_speed, double cfl, double h, double max_dt,
                        const StepParams& p) {
  return std::min(cfl_time_step(max_speed, p.gravity.norm(), cfl, h, max_dt),
                  capillary_time_step(p.density, p.surface_tension, h));
}

double next_substep(double remaining, double cfl_dt) {
  // A remainder within round-off of the CFL step is taken whole. The CFL step is capped at the
  // frame's length, and a frame's remainder (frame_end - frame_start, each a multiple of
  // 1 / fps) can exceed that length by an ulp: compared exactly, a frame the CFL rule does not
  // limit was split into two half steps (a resting pool: 548 substeps for 480 frames).
  if (cfl_dt >= remaining * (1.0 - 1e-12)) return remaining;
  if (2.0 * cfl_dt > remaining) return 0.5 * remaining;
  return cfl_dt;
}

}  // namespace tide
