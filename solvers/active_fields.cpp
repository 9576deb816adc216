#include "solvers/active_fields.h"

#include <algorithm>

#include "solvers/liquid_level_set.h"

namespace tide {

int active_region_rings(int extrapolation_layers) {
  return kLiquidBandCells + kColliderLiquidCells + std::max(extrapolation_layers, 0);
}

const ActiveRegion* enter_active_region(const Grid& grid, const SolidGeometry& solids,
                                        const LiquidSurfaceParams& surface, int rings,
                                        RegionFields which, SimState& s) {
  // Built into the spare region's storage, which then swaps with the last scratch region: the
  // lists keep their capacity from substep to substep (no allocation, no page faults).
  ActiveRegion& next = s.spare_region;
  if (!build_active_region(grid, s.bins.occupied, rings, next)) {
    forget_active_region(s);
    return nullptr;
  }
  // No region yet (the first substep, a resume): the whole fields.
  const ActiveRegion* scratch = s.scratch_region ? &*s.scratch_region : nullptr;
  fill_cells(grid, scratch, s.liquid_phi, liquid_phi_far(grid, surface));
  fill_faces(grid, scratch, s.face_valid, std::uint8_t{0});
  if (which == RegionFields::kAll) {
    const ActiveRegion* velocity = s.velocity_region ? &*s.velocity_region : nullptr;
    fill_faces(grid, velocity, s.face_velocity, 0.0);
    fill_faces(grid, velocity, s.face_weight, 0.0);
    if (s.face_velocity_saved.size() > 0) fill_faces(grid, velocity, s.face_velocity_saved, 0.0);
    // The boundary stages write their lists of faces wherever the liquid is (a moving solid's
    // velocity); the lists of the last substep, which a collider that moved since has changed.
    for (FaceId f : s.solid_faces_written) s.face_velocity[f] = 0.0;
    s.solid_faces_written.clear();
    for (const NearSolidFace& n : solids.near_solid_faces) s.solid_faces_written.push_back(n.face);
    for (const NearSolidFace& n : solids.collider_interior_faces)
      s.solid_faces_written.push_back(n.face);
    if (s.velocity_region)
      *s.velocity_region = next;  // (a copy into the lists it has)
    else
      s.velocity_region = next;
  }
  if (!s.scratch_region) s.scratch_region.emplace();
  std::swap(*s.scratch_region, next);
  return &*s.scratch_region;
}

void forget_active_region(SimState& s) {
  s.scratch_region.reset();
  s.velocity_region.reset();
  s.solid_faces_written.clear();
  s.pressure_cells.reset();
}

}  // namespace tide
