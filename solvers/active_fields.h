#pragma once
// Keeps the state's grid fields at their background values outside the region the stages work
// on (grids/active_region.h), so that every stage can work on the region alone and still leave
// the fields as a pass over the whole grid would: before a stage that rebuilt the bins works on
// a new region, the fields of the last region go back to their background.
//
// The background: face_velocity, face_weight and face_velocity_saved 0, face_valid 0,
// liquid_phi its far value (liquid_phi_far). cell_pressure is not reset here (it is the next
// solve's first guess): the projection clears the last solve's cells (SimState::pressure_cells).

#include "grids/active_region.h"
#include "grids/grid.h"
#include "grids/solid_geometry.h"
#include "solvers/sim_state.h"
#include "solvers/step_params.h"

namespace tide {

// What the caller is about to rewrite: a substep every field above; the density correction
// only liquid_phi and face_valid (it leaves the velocities of the frame's last substep).
enum class RegionFields { kAll, kLevelSetAndValid };

// The rings of cells around the particles that hold every write of a stage whose
// extrapolation runs `extrapolation_layers` layers: the level set's band, a collider cell
// beside the liquid (extend_into_colliders) and the layers beyond the fluid cells' faces.
int active_region_rings(int extrapolation_layers);

// Reads s.bins, solids (the faces the boundary stages write wherever they are: the faces near
// solids, the colliders' inside; the domain walls' faces they set to 0, the background);
// writes the fields of `which` back to their background on their last region, and s's
// regions. Returns the new region, the cells within `rings` cells of a particle: null on grids
// that work on the whole grid.
const ActiveRegion* enter_active_region(const Grid& grid, const SolidGeometry& solids,
                                        const LiquidSurfaceParams& surface, int rings,
                                        RegionFields which, SimState& s);

// For a stage about to work on the whole grid (StepParams::whole_grid): the fields may then
// differ from their background anywhere, so the next region starts from the whole grid.
void forget_active_region(SimState& s);

}  // namespace tide
