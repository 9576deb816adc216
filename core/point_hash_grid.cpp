#include "core/point_hash_grid.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>

namespace tide {

PointHashGrid::PointHashGrid(double bucket_size, Index table_size)
    : bucket_size_(bucket_size), table_size_(std::max<Index>(table_size, 1)) {
  if (!(bucket_size > 0.0) || !std::isfinite(bucket_size)) {
    throw std::invalid_argument("PointHashGrid: bucket_size must be positive and finite, got " +
                                std::to_string(bucket_size));
  }
  // All buckets empty, so queries before the first build() find nothing.
  bucket_start_.assign(static_cast<std::size_t>(table_size_) + 1, 0);
}

void PointHashGrid::build(std::span<const Vec2> points) {
  if (points.size() > static_cast<std::size_t>(std::numeric_limits<Index>::max())) {
    throw std::invalid_argument("PointHashGrid: too many points for Index");
  }
  const auto n = static_cast<Index>(points.size());

  std::vector<Index> bucket(points.size());
  bucket_start_.assign(static_cast<std::size_t>(table_size_) + 1, 0);
  for (Index i = 0; i < n; ++i) {
    bucket[i] = bucket_of(detail::point_hash_cell(points[i].x() / bucket_size_),
                          detail::point_hash_cell(points[i].y() / bucket_size_));
    ++bucket_start_[bucket[i] + 1];
  }
  for (Index b = 0; b < table_size_; ++b) bucket_start_[b + 1] += bucket_start_[b];

  // Counting sort, filled in index order so each bucket lists its points by increasing index.
  points_.resize(points.size());
  point_index_.resize(points.size());
  std::vector<Index> next(bucket_start_.begin(), bucket_start_.end() - 1);
  for (Index i = 0; i < n; ++i) {
    const Index k = next[bucket[i]]++;
    points_[k] = points[i];
    point_index_[k] = i;
  }
}

std::vector<Index> PointHashGrid::within(const Vec2& x, double radius) const {
  std::vector<Index> result;
  for_each_within(x, radius, [&](Index i) { result.push_back(i); });
  return result;
}

Index PointHashGrid::bucket_of(long long ix, long long iy) const {
  // Large-prime xor hash (Teschner et al. 2003) in unsigned arithmetic, so negative cells wrap
  // without overflow UB. Folding the high half in spreads the products over small tables too.
  std::uint64_t h =
      static_cast<std::uint64_t>(ix) * 73856093ULL ^ static_cast<std::uint64_t>(iy) * 19349663ULL;
  h ^= h >> 32;
  return static_cast<Index>(h % static_cast<std::uint64_t>(table_size_));
}

void PointHashGrid::check_radius(double radius) const {
  // The relative slack admits a radius computed as bucket_size / 2 with rounding error.
  const double limit = 0.5 * bucket_size_ * (1.0 + 1e-12);
  if (!(radius >= 0.0) || radius > limit) {
    throw std::invalid_argument(
        "PointHashGrid: search radius " + std::to_string(radius) +
        " must be in [0, bucket_size / 2 = " + std::to_string(0.5 * bucket_size_) + "]");
  }
}

}  // namespace tide
