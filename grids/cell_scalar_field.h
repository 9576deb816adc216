#pragma once
// A scalar sampled at cell centres of a grid (the seed's CellCenteredScalarGrid: it holds the
// liquid signed distance there), with interpolation and gradient at any point. A thin view: the
// values are a plain CellField, so stages that only index by cell keep using the vector.

#include <utility>

#include "grids/grid.h"

namespace tide {

class CellScalarField {
 public:
  // values.size() must be grid.num_cells(); the grid must outlive the field.
  CellScalarField(const Grid& grid, CellField values) : grid_(&grid), values_(std::move(values)) {}

  // Bilinear interpolation between cell centres (constant beyond the outermost centres).
  double sample(const Vec2& x) const { return grid_->cell_stencil(x).apply(values_); }

  // Gradient of the interpolant at x by central differences of half a cell; exact for fields
  // linear over the cells around x.
  Vec2 gradient(const Vec2& x) const {
    const double e = 0.5 * grid_->min_cell_size();
    return Vec2(sample(x + Vec2(e, 0.0)) - sample(x - Vec2(e, 0.0)),
                sample(x + Vec2(0.0, e)) - sample(x - Vec2(0.0, e))) /
           (2.0 * e);
  }

  double operator[](CellId c) const { return values_[c]; }
  const CellField& values() const { return values_; }
  CellField& values() { return values_; }
  const Grid& grid() const { return *grid_; }

 private:
  const Grid* grid_;
  CellField values_;
};

}  // namespace tide
