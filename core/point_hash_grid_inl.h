#pragma once
// Template part of PointHashGrid; included at the end of core/point_hash_grid.h.

#include <algorithm>
#include <array>
#include <cmath>

#include "core/point_hash_grid.h"

namespace tide {
namespace detail {

// Integer cell coordinate floor(v) for v = coordinate / bucket_size. Saturates far out of range
// (and maps NaN to the lower limit) so the conversion to an integer is always defined; such
// points only share a bucket with their far neighbours and never pass a distance test wrongly.
inline long long point_hash_cell(double v) {
  constexpr double kLimit = 4611686018427387904.0;  // 2^62, well inside long long
  const double f = std::floor(v);
  if (!(f > -kLimit)) return -static_cast<long long>(kLimit);
  if (f > kLimit) return static_cast<long long>(kLimit);
  return static_cast<long long>(f);
}

}  // namespace detail

template <class Fn>
void PointHashGrid::for_each_within(const Vec2& x, double radius, Fn&& fn) const {
  check_radius(radius);
  // Visit the cells the disk [x - r, x + r] overlaps on each axis. With r <= bucket_size / 2
  // these are at most the 2 x 2 cells nearest x (the cell of x and its neighbour on the nearer
  // side). Computing them from x -/+ r rather than from which half of the cell x lies in keeps
  // the search exact under rounding: fl(x - r) <= p <= fl(x + r) for every point p within r, and
  // p -> floor(p / bucket_size) is monotone, so p's cell is always among those visited.
  const long long x0 = detail::point_hash_cell((x.x() - radius) / bucket_size_);
  const long long y0 = detail::point_hash_cell((x.y() - radius) / bucket_size_);
  // The tiny radius tolerance of check_radius can add a third cell per axis, never more.
  const long long x1 = std::min(detail::point_hash_cell((x.x() + radius) / bucket_size_), x0 + 2);
  const long long y1 = std::min(detail::point_hash_cell((x.y() + radius) / bucket_size_), y0 + 2);

  // Distinct cells may hash to one bucket: sort and deduplicate the bucket ids so each bucket is
  // scanned once, in increasing id order (the documented, deterministic visiting order).
  std::array<Index, 9> buckets{};
  int count = 0;
  for (long long iy = y0; iy <= y1; ++iy) {
    for (long long ix = x0; ix <= x1; ++ix) {
      // Sorted insertion that skips a bucket already listed (at most 9 entries).
      const Index id = bucket_of(ix, iy);
      int k = 0;
      while (k < count && buckets[k] < id) ++k;
      if (k < count && buckets[k] == id) continue;
      for (int m = count; m > k; --m) buckets[m] = buckets[m - 1];
      buckets[k] = id;
      ++count;
    }
  }

  const double radius2 = radius * radius;
  for (int b = 0; b < count; ++b) {
    const Index first = bucket_start_[buckets[b]];
    const Index last = bucket_start_[buckets[b] + 1];
    for (Index k = first; k < last; ++k) {
      if ((points_[k] - x).squaredNorm() <= radius2) fn(point_index_[k]);
    }
  }
}

}  // namespace tide
