#pragma once
// The whole simulation state: particles and the grid fields of the last substep. A plain struct;
// every stage names the members it reads and writes.

#include <cstdint>
#include <optional>
#include <vector>

#include "core/particles.h"
#include "grids/active_region.h"
#include "grids/grid.h"
#include "solvers/fluid_sources.h"
#include "transfer/particle_bins.h"

namespace tide {

struct SimState {
  double time = 0.0;  // simulated time [s]
  Particles particles;
  FaceField face_velocity;        // [m/s], normal component on each face
  FaceField face_velocity_saved;  // after P2G, before forces (the FLIP reference)
  // Advection-reflection's reflecting half step only (solvers/advection_reflection.h): the
  // field the projection received, and its reflection 2 P u - u that the particles receive.
  FaceField face_velocity_unprojected, face_velocity_reflected;
  FaceField face_weight;          // P2G kernel weight sums
  CellField liquid_phi;           // liquid signed distance at cell centres [m]
  CellField cell_pressure;        // [Pa], 0 outside the fluid; the next solve's first guess
  // sigma kappa [Pa] on the fluid-air faces, the pressure at the free surface (surface tension
  // only; scratch of the substep)
  FaceField face_surface_pressure;
  std::vector<std::uint8_t> face_valid;  // 1 where face_velocity is known this substep
  ParticleBins bins;              // particles by cell (rebuilt each substep)
  std::vector<Vec2> start_positions;  // before advection (only with colliders: the sweep)
  std::vector<Vec2> particle_grid_velocity;  // face_velocity at each particle after G2P (scratch)
  // The density correction's scratch (solvers/density_correction.cpp), left at 0 (cell_void: 1)
  // between its calls.
  CellField cell_density;
  std::vector<std::uint8_t> cell_void;
  FaceField face_displacement;
  // Largest velocity component the next substep's CFL rule sees [m/s]: the fluid cells' after
  // each substep, the particles' before the first.
  double cfl_speed = 0.0;
  // Where the fields may differ from their background (solvers/active_fields.h), the region of
  // the last stage that wrote them; none (the whole grid) before the first substep, after a
  // resume and on grids that work whole. face_velocity, face_weight and face_velocity_saved:
  // the last substep's; liquid_phi and face_valid: the last substep's or density correction's.
  std::optional<ActiveRegion> velocity_region, scratch_region;
  ActiveRegion spare_region;  // storage the next region is built in (solvers/active_fields.cpp)
  // Faces the boundary stages wrote outside the region (those near solids, the colliders' inside)
  std::vector<FaceId> solid_faces_written;
  // The cells of the last pressure solve, where cell_pressure may be nonzero (none: anywhere).
  std::optional<std::vector<CellId>> pressure_cells;
  SourceState sources;  // random stream and volume accounts of the sources and drains
};

}  // namespace tide
