#pragma once
// The step's guard against blow-ups (issue 6): after every stage, one parallel scan of the
// arrays the stage wrote. The first non-finite value (NaN or +-infinity) stops the run with a
// SimulationError naming the stage, the array, the element (face, cell or particle id) and where
// it is in the domain; the caller adds the frame and substep (apps/simulation.cpp), and the app
// maps the error to exit status 3 (contract.md). Frames already written stay on disk.

#include <cstddef>
#include <span>
#include <string_view>
#include <vector>

#include "core/types.h"
#include "grids/active_region.h"
#include "grids/grid.h"

namespace tide {

// Index of the first non-finite entry of `values`, or -1 when every entry is finite. Fixed
// blocks are scanned in parallel with a vectorised, branch-free sum of x - x (0 for finite x,
// NaN otherwise); only a block holding a bad value is searched for its first one, and blocks
// are combined in order, so the answer is the lowest such index at any thread count.
std::ptrdiff_t first_non_finite(std::span<const double> values);

// The same over the 2 components of each element: the index of the first element with a
// non-finite component.
std::ptrdiff_t first_non_finite(std::span<const Vec2> values);

// Each throws SimulationError("stage STAGE: NAME is VALUE at ...") at the first non-finite entry:
//   faces:     "at face F (x-face at (X, Y) m)"   values has grid.num_faces() entries
//   cells:     "at cell C (centre (X, Y) m)"      values has grid.num_cells() entries
//   particles: "at particle P, position (X, Y) m" values and position have one entry per particle
// With a region (grids/active_region.h) only its faces (cells), and `also` (the faces the
// boundary stages write along solids, anywhere), are scanned: the step's stages write nothing
// else, and the fields hold their (finite) background values outside them. The face named is
// the lowest bad id of both.
void require_finite_on_faces(const Grid& grid, std::string_view stage, std::string_view name,
                             const FaceField& values, const ActiveRegion* region = nullptr,
                             std::span<const FaceId> also = {});
void require_finite_on_cells(const Grid& grid, std::string_view stage, std::string_view name,
                             const CellField& values, const ActiveRegion* region = nullptr);
void require_finite_on_particles(std::string_view stage, std::string_view name,
                                 const std::vector<Vec2>& values,
                                 const std::vector<Vec2>& position);

}  // namespace tide
