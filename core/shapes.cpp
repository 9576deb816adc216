#include "core/shapes.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "core/error.h"

namespace tide {
namespace {

bool is_finite(const Vec2& v) { return std::isfinite(v.x()) && std::isfinite(v.y()); }

std::string format_vec(const Vec2& v) {
  std::ostringstream out;
  out << '[' << v.x() << ", " << v.y() << ']';
  return out.str();
}

// Distance from x to the segment [p, q]. A degenerate segment (p == q) is the point p.
double segment_distance(const Vec2& x, const Vec2& p, const Vec2& q) {
  const Vec2 e = q - p;
  const double len2 = e.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((x - p).dot(e) / len2, 0.0, 1.0) : 0.0;
  return (x - (p + t * e)).norm();
}

// Twice the signed area (shoelace); positive for counter-clockwise vertices.
double twice_signed_area(const std::vector<Vec2>& v) {
  double sum = 0.0;
  for (std::size_t i = 0, j = v.size() - 1; i < v.size(); j = i++) {
    sum += v[j].x() * v[i].y() - v[i].x() * v[j].y();
  }
  return sum;
}

// (b - a) x (c - a): positive when c lies left of the line from a to b, 0 on it.
double orient(const Vec2& a, const Vec2& b, const Vec2& c) {
  return (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
}

// Whether c, on the line through a and b, lies within the segment's box (so on the segment).
bool within(const Vec2& a, const Vec2& b, const Vec2& c) {
  return std::min(a.x(), b.x()) <= c.x() && c.x() <= std::max(a.x(), b.x()) &&
         std::min(a.y(), b.y()) <= c.y() && c.y() <= std::max(a.y(), b.y());
}

// Whether the closed segments [p1, q1] and [p2, q2] share a point (a crossing or a touch).
bool segments_meet(const Vec2& p1, const Vec2& q1, const Vec2& p2, const Vec2& q2) {
  const double o1 = orient(p1, q1, p2), o2 = orient(p1, q1, q2);
  const double o3 = orient(p2, q2, p1), o4 = orient(p2, q2, q1);
  if (((o1 > 0 && o2 < 0) || (o1 < 0 && o2 > 0)) && ((o3 > 0 && o4 < 0) || (o3 < 0 && o4 > 0)))
    return true;
  return (o1 == 0 && within(p1, q1, p2)) || (o2 == 0 && within(p1, q1, q2)) ||
         (o3 == 0 && within(p2, q2, p1)) || (o4 == 0 && within(p2, q2, q1));
}

// Whether every vertex lies on one line, relative to the polygon's extent (no area at all).
bool all_collinear(const std::vector<Vec2>& v, double extent) {
  std::size_t far = 0;
  for (std::size_t i = 1; i < v.size(); ++i)
    if ((v[i] - v[0]).squaredNorm() > (v[far] - v[0]).squaredNorm()) far = i;
  for (const Vec2& x : v)
    if (std::abs(orient(v[0], v[far], x)) > 1e-12 * extent * extent) return false;
  return true;
}

// The first two edges of a polygon that meet other than at the vertex adjacent edges share, as
// their starting vertices (edge k runs from vertex k to the next one), or nullopt for a simple
// polygon. A vertex repeated right after itself is one vertex (its zero-length edge is no
// crossing). Adjacent edges meet wrongly when the second folds back along the first. The others
// are tested pairwise among those whose ranges overlap along one axis (edges sorted by their
// smallest coordinate on it), the axis along which the edges are shorter in all: the usual
// outline costs about n log n. Outlines long along both axes (a square spiral) still cost up to
// n^2 (a 50,000-vertex comb took 7.8 s along the wrong axis).
std::optional<std::pair<std::size_t, std::size_t>> first_crossing(const std::vector<Vec2>& v) {
  std::vector<std::size_t> at;  // the vertices kept, as indices into v
  for (std::size_t i = 0; i < v.size(); ++i)
    if (at.empty() || v[i] != v[at.back()]) at.push_back(i);
  while (at.size() > 1 && v[at.back()] == v[at.front()]) at.pop_back();
  const std::size_t m = at.size();
  if (m < 3) return std::nullopt;  // no area: the caller says so
  const auto start = [&](std::size_t k) { return v[at[k]]; };
  const auto end = [&](std::size_t k) { return v[at[(k + 1) % m]]; };
  for (std::size_t k = 0; k < m; ++k) {
    const Vec2 a = start(k), b = end(k), c = end((k + 1) % m);
    if (orient(a, b, c) == 0 && (c - b).dot(a - b) > 0) return std::pair(at[k], at[(k + 1) % m]);
  }
  if (m == 3) return std::nullopt;  // every pair of edges is adjacent
  double extent_x = 0.0, extent_y = 0.0;
  for (std::size_t k = 0; k < m; ++k) {
    extent_x += std::abs(end(k).x() - start(k).x());
    extent_y += std::abs(end(k).y() - start(k).y());
  }
  const int axis = extent_x <= extent_y ? 0 : 1;
  const auto low = [&](std::size_t k) { return std::min(start(k)[axis], end(k)[axis]); };
  const auto high = [&](std::size_t k) { return std::max(start(k)[axis], end(k)[axis]); };
  std::vector<std::size_t> by_low(m);
  for (std::size_t k = 0; k < m; ++k) by_low[k] = k;
  std::sort(by_low.begin(), by_low.end(), [&](std::size_t i, std::size_t j) {
    return low(i) < low(j) || (low(i) == low(j) && i < j);
  });
  std::optional<std::pair<std::size_t, std::size_t>> first;
  for (std::size_t a = 0; a < m; ++a) {
    const std::size_t i = by_low[a];
    for (std::size_t b = a + 1; b < m && low(by_low[b]) <= high(i); ++b) {
      const std::size_t j = by_low[b];
      if ((i + 1) % m == j || (j + 1) % m == i) continue;  // adjacent: tested above
      if (!segments_meet(start(i), end(i), start(j), end(j))) continue;
      const std::pair pair(at[std::min(i, j)], at[std::max(i, j)]);
      if (!first || pair < *first) first = pair;
    }
  }
  return first;
}

}  // namespace

Shape Shape::box(const Vec2& min, const Vec2& max) {
  if (!is_finite(min) || !is_finite(max)) {
    throw InputError("box: min and max must be finite, got min " + format_vec(min) + ", max " +
                     format_vec(max));
  }
  if (!(min.x() < max.x() && min.y() < max.y())) {
    throw InputError("box: min must be less than max on both axes, got min " + format_vec(min) +
                     ", max " + format_vec(max));
  }
  Shape s;
  s.kind_ = Kind::kBox;
  s.a_ = min;
  s.b_ = max;
  return s;
}

Shape Shape::circle(const Vec2& center, double radius) {
  if (!is_finite(center)) {
    throw InputError("circle: center must be finite, got " + format_vec(center));
  }
  if (!(radius > 0.0) || !std::isfinite(radius)) {
    std::ostringstream msg;
    msg << "circle: radius must be positive and finite, got " << radius;
    throw InputError(msg.str());
  }
  Shape s;
  s.kind_ = Kind::kCircle;
  s.a_ = center;
  s.radius_ = radius;
  return s;
}

Shape Shape::polygon(std::vector<Vec2> vertices) {
  if (vertices.size() < 3) {
    throw InputError("polygon: needs at least 3 vertices, got " + std::to_string(vertices.size()));
  }
  Vec2 lo = vertices.front();
  Vec2 hi = vertices.front();
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    if (!is_finite(vertices[i])) {
      throw InputError("polygon: vertex " + std::to_string(i) +
                       " is not finite: " + format_vec(vertices[i]));
    }
    lo = lo.cwiseMin(vertices[i]);
    hi = hi.cwiseMax(vertices[i]);
  }
  // Zero area relative to the polygon's own scale, so that collinear vertices are rejected
  // whatever the units, while a genuinely thin polygon still passes. A figure eight has zero
  // area too: it is refused as what it is, not simple.
  const double extent = (hi - lo).maxCoeff();
  if (!(extent > 0.0) || all_collinear(vertices, extent)) {
    throw InputError("polygon: vertices enclose zero area (collinear or repeated points)");
  }
  if (const auto crossing = first_crossing(vertices)) {
    const auto edge = [&](std::size_t k) {
      return "the edge from vertex " + std::to_string(k) + " " + format_vec(vertices[k]);
    };
    throw InputError("polygon: not simple: " + edge(crossing->first) + " and " +
                     edge(crossing->second) +
                     " cross or touch (the vertices must trace the outline once, without "
                     "crossing itself)");
  }
  const double area2 = std::abs(twice_signed_area(vertices));
  if (!(area2 > 1e-12 * extent * extent)) {
    throw InputError("polygon: vertices enclose zero area (collinear or repeated points)");
  }
  Shape s;
  s.kind_ = Kind::kPolygon;
  s.vertices_ = std::move(vertices);
  return s;
}

Shape Shape::union_of(std::vector<Shape> parts) {
  if (parts.empty()) throw InputError("union: needs at least 1 part, got 0");
  Shape s;
  s.kind_ = Kind::kUnion;
  s.parts_ = std::move(parts);
  return s;
}

Shape Shape::intersection_of(std::vector<Shape> parts) {
  if (parts.empty()) throw InputError("intersection: needs at least 1 part, got 0");
  Shape s;
  s.kind_ = Kind::kIntersection;
  s.parts_ = std::move(parts);
  return s;
}

Shape Shape::difference_of(std::vector<Shape> parts) {
  if (parts.size() < 2) {
    throw InputError("difference: needs at least 2 parts (a shape and what to remove), got " +
                     std::to_string(parts.size()));
  }
  Shape s;
  s.kind_ = Kind::kDifference;
  s.parts_ = std::move(parts);
  return s;
}

Shape Shape::inverted() const {
  Shape s = *this;
  s.invert_ = !invert_;
  return s;
}

Shape Shape::moved(const Vec2& offset, double angle, const Vec2& center) const {
  Shape s;
  s.kind_ = Kind::kMoved;
  s.parts_ = {*this};
  s.a_ = center + offset;
  s.b_ = center;
  s.cos_ = std::cos(angle);
  s.sin_ = std::sin(angle);
  return s;
}

double Shape::signed_distance(const Vec2& x) const {
  const double d = raw_distance(x);
  return invert_ ? -d : d;
}

double Shape::raw_distance(const Vec2& x) const {
  switch (kind_) {
    case Kind::kBox: {
      // Per-axis distance beyond the half extents: the positive part gives the exterior
      // Euclidean distance, the largest (negative) component the interior one.
      const Vec2 center = 0.5 * (a_ + b_);
      const Vec2 half = 0.5 * (b_ - a_);
      const Vec2 q = (x - center).cwiseAbs() - half;
      const double outside = q.cwiseMax(0.0).norm();
      const double inside = std::min(q.maxCoeff(), 0.0);
      return outside + inside;
    }
    case Kind::kCircle:
      return (x - a_).norm() - radius_;
    case Kind::kPolygon: {
      double dist = std::numeric_limits<double>::infinity();
      bool inside = false;
      const std::size_t n = vertices_.size();
      for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
        const Vec2& p = vertices_[j];
        const Vec2& q = vertices_[i];
        dist = std::min(dist, segment_distance(x, p, q));
        // Crossing test with a ray towards +x; the half-open rule on y counts a vertex on the
        // ray once, so the parity is right for either orientation.
        if ((p.y() > x.y()) != (q.y() > x.y())) {
          const double cross_x = p.x() + (x.y() - p.y()) * (q.x() - p.x()) / (q.y() - p.y());
          if (x.x() < cross_x) inside = !inside;
        }
      }
      return inside ? -dist : dist;
    }
    case Kind::kUnion: {
      double d = std::numeric_limits<double>::infinity();
      for (const Shape& part : parts_) d = std::min(d, part.signed_distance(x));
      return d;
    }
    case Kind::kIntersection: {
      double d = -std::numeric_limits<double>::infinity();
      for (const Shape& part : parts_) d = std::max(d, part.signed_distance(x));
      return d;
    }
    case Kind::kDifference: {
      double d = parts_.front().signed_distance(x);
      for (std::size_t i = 1; i < parts_.size(); ++i)
        d = std::max(d, -parts_[i].signed_distance(x));
      return d;
    }
    case Kind::kMoved: {
      // Back to the shape's own frame: R(-angle) (x - center - offset) + center.
      const Vec2 r = x - a_;
      return parts_.front().signed_distance(
          Vec2(cos_ * r.x() + sin_ * r.y(), -sin_ * r.x() + cos_ * r.y()) + b_);
    }
  }
  return std::numeric_limits<double>::quiet_NaN();  // unreachable: every Kind is handled
}

Vec2 Shape::normal(const Vec2& x, double h) const {
  if (!(h > 0.0)) throw std::invalid_argument("Shape::normal: step h must be positive");
  const Vec2 ex(h, 0.0);
  const Vec2 ey(0.0, h);
  const Vec2 grad((signed_distance(x + ex) - signed_distance(x - ex)) / (2.0 * h),
                  (signed_distance(x + ey) - signed_distance(x - ey)) / (2.0 * h));
  const double len = grad.norm();
  // A signed distance has a unit gradient almost everywhere; a (near) zero difference means x
  // sits on a ridge or centre (e.g. the middle of a circle) where no normal is defined.
  if (!(len > 1e-12)) return Vec2::Zero();
  return grad / len;
}

std::optional<Box2> Shape::bounds() const {
  if (invert_) return std::nullopt;
  switch (kind_) {
    case Kind::kBox:
      return Box2{a_, b_};
    case Kind::kCircle: {
      const Vec2 r(radius_, radius_);
      return Box2{a_ - r, a_ + r};
    }
    case Kind::kPolygon: {
      Box2 box{vertices_.front(), vertices_.front()};
      for (const Vec2& v : vertices_) {
        box.min = box.min.cwiseMin(v);
        box.max = box.max.cwiseMax(v);
      }
      return box;
    }
    case Kind::kUnion: {
      std::optional<Box2> box;
      for (const Shape& part : parts_) {
        const std::optional<Box2> b = part.bounds();
        if (!b) return std::nullopt;
        if (!box) {
          box = *b;
        } else {
          box->min = box->min.cwiseMin(b->min);
          box->max = box->max.cwiseMax(b->max);
        }
      }
      return box;
    }
    case Kind::kIntersection: {
      // Every bounded part confines the intersection, so unbounded parts are simply skipped.
      std::optional<Box2> box;
      for (const Shape& part : parts_) {
        const std::optional<Box2> b = part.bounds();
        if (!b) continue;
        if (!box) {
          box = *b;
        } else {
          box->min = box->min.cwiseMax(b->min);
          box->max = box->max.cwiseMin(b->max);
        }
      }
      // Disjoint parts leave an empty intersection; collapse it to a degenerate box rather
      // than hand callers a box with min > max.
      if (box) box->max = box->max.cwiseMax(box->min);
      return box;
    }
    case Kind::kDifference:
      return parts_.front().bounds();
    case Kind::kMoved: {
      // The moved corners of the part's box bound the moved part.
      const std::optional<Box2> b = parts_.front().bounds();
      if (!b) return std::nullopt;
      std::optional<Box2> box;
      for (const Vec2& corner : {b->min, b->max, Vec2(b->min.x(), b->max.y()),
                                 Vec2(b->max.x(), b->min.y())}) {
        const Vec2 r = corner - b_;
        const Vec2 x = Vec2(cos_ * r.x() - sin_ * r.y(), sin_ * r.x() + cos_ * r.y()) + a_;
        if (!box) box = Box2{x, x};
        box->min = box->min.cwiseMin(x);
        box->max = box->max.cwiseMax(x);
      }
      return box;
    }
  }
  return std::nullopt;  // unreachable
}

}  // namespace tide
