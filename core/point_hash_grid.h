#pragma once
// Neighbour search over a point set with a uniform spatial hash (the seed's PointHashGridSearcher,
// after Kim's "Fluid Engine Development"). Points are counting-sorted into buckets once per
// build(); a query visits the 2 x 2 buckets nearest the query point, which is enough because the
// bucket size is at least twice the largest search radius (checked: a larger radius throws
// std::invalid_argument).

#include <span>
#include <vector>

#include "core/types.h"

namespace tide {

class PointHashGrid {
 public:
  // bucket_size [m] >= 2 * the largest radius that will be queried.
  // table_size: number of hash buckets (rounded up to at least 1).
  PointHashGrid(double bucket_size, Index table_size);

  // Rebuilds the buckets over `points` (indices into this span are what queries return).
  void build(std::span<const Vec2> points);

  // Calls fn(i) for every point i with |points[i] - x| <= radius (order: by bucket, then by
  // index within the bucket; deterministic).
  template <class Fn>
  void for_each_within(const Vec2& x, double radius, Fn&& fn) const;

  std::vector<Index> within(const Vec2& x, double radius) const;

  double bucket_size() const { return bucket_size_; }

 private:
  Index bucket_of(long long ix, long long iy) const;
  void check_radius(double radius) const;

  double bucket_size_;
  Index table_size_;
  std::vector<Vec2> points_;        // copy, sorted by bucket
  std::vector<Index> point_index_;  // original index of points_[k]
  std::vector<Index> bucket_start_;  // size table_size_ + 1
};

}  // namespace tide

#include "core/point_hash_grid_inl.h"
