#include "solvers/finite_check.h"

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <type_traits>

#include "core/error.h"
#include "core/parallel.h"

namespace tide {
namespace {

constexpr std::uint64_t kExponentBits = 0x7ff0000000000000ULL;

bool is_non_finite(double v) {
  return (std::bit_cast<std::uint64_t>(v) & kExponentBits) == kExponentBits;
}

// First non-finite of doubles[0, n), or (given ids) the first k with doubles[ids[k]]
// non-finite: blocks of 8192 values (64 KiB) per task.
template <class At = std::nullptr_t>
std::ptrdiff_t first_non_finite_doubles(const double* values, std::size_t n, At ids = nullptr) {
  const auto v = [=](std::size_t i) {
    if constexpr (std::is_same_v<At, std::nullptr_t>)
      return values[i];
    else
      return values[ids[i]];
  };
  return reduce_blocks_ordered(
      n, std::ptrdiff_t{-1},
      [&](std::size_t begin, std::size_t end) -> std::ptrdiff_t {
        // Branch-free over the block, then a search only if something was found. x - x is 0
        // for a finite x and NaN for NaN and +-inf, so the block's sum of them is NaN exactly
        // when it holds a bad value. Eight independent sums (the compiler may not reorder
        // floating-point additions itself) let it use vector instructions; an integer test of
        // the exponent bits would need 64-bit vector compares, which baseline x86-64 lacks.
        double lane[8] = {};
        std::size_t i = begin;
        for (; i + 8 <= end; i += 8)
          for (int k = 0; k < 8; ++k) lane[k] += v(i + k) - v(i + k);
        for (; i < end; ++i) lane[0] += v(i) - v(i);
        double sum = 0.0;
        for (double l : lane) sum += l;
        if (sum == 0.0) return -1;
        for (std::size_t i = begin; i < end; ++i)
          if (is_non_finite(v(i))) return static_cast<std::ptrdiff_t>(i);
        return -1;
      },
      [](std::ptrdiff_t a, std::ptrdiff_t b) { return a >= 0 ? a : b; }, 8192);
}

std::string number(double v) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.6g", v);
  return text;
}

std::string point(const Vec2& x) {
  // One snprintf rather than "(" + std::string: GCC 12 warns (-Wrestrict) on that concatenation
  // without cause (its bug 105329).
  char text[80];
  std::snprintf(text, sizeof(text), "(%.6g, %.6g) m", x.x(), x.y());
  return text;
}

[[noreturn]] void fail(std::string_view stage, std::string_view name, double value,
                       const std::string& where) {
  throw SimulationError("stage " + std::string(stage) + ": " + std::string(name) + " is " +
                        number(value) + " at " + where);
}

}  // namespace

std::ptrdiff_t first_non_finite(std::span<const double> values) {
  return first_non_finite_doubles(values.data(), values.size());
}

std::ptrdiff_t first_non_finite(std::span<const Vec2> values) {
  static_assert(sizeof(Vec2) == 2 * sizeof(double), "Vec2 must be two packed doubles");
  const std::ptrdiff_t bad =
      first_non_finite_doubles(values.empty() ? nullptr : values.data()->data(), 2 * values.size());
  return bad < 0 ? -1 : bad / 2;
}

namespace {

// Throws at the first non-finite entry of `values` (given ids, of its entries at ids, in
// increasing id, and at the ids of `also`), placed by where(index).
template <class Where>
void require_finite_doubles(std::string_view stage, std::string_view name,
                            std::span<const double> values, const std::vector<Index>* ids,
                            std::span<const Index> also, Where&& where) {
  std::ptrdiff_t bad = -1;
  if (ids == nullptr) {
    bad = first_non_finite(values);
  } else {
    bad = first_non_finite_doubles(values.data(), ids->size(), ids->data());
    if (bad >= 0) bad = (*ids)[static_cast<std::size_t>(bad)];
    for (const Index id : also)
      if (is_non_finite(values[static_cast<std::size_t>(id)]) && (bad < 0 || id < bad)) bad = id;
  }
  if (bad < 0) return;
  fail(stage, name, values[static_cast<std::size_t>(bad)], where(static_cast<Index>(bad)));
}

}  // namespace

void require_finite_on_faces(const Grid& grid, std::string_view stage, std::string_view name,
                             const FaceField& values, const ActiveRegion* region,
                             std::span<const FaceId> also) {
  require_finite_doubles(stage, name, std::span<const double>(values.data(), values.size()),
                         region ? &region->faces : nullptr, also, [&](FaceId f) {
                           return "face " + std::to_string(f) + " (" +
                                  (grid.face_axis(f) == Axis::kX ? "x" : "y") + "-face at " +
                                  point(grid.face_center(f)) + ")";
                         });
}

void require_finite_on_cells(const Grid& grid, std::string_view stage, std::string_view name,
                             const CellField& values, const ActiveRegion* region) {
  require_finite_doubles(stage, name, std::span<const double>(values.data(), values.size()),
                         region ? &region->cells : nullptr, {}, [&](CellId c) {
                           return "cell " + std::to_string(c) + " (centre " +
                                  point(grid.cell_center(c)) + ")";
                         });
}

void require_finite_on_particles(std::string_view stage, std::string_view name,
                                 const std::vector<Vec2>& values,
                                 const std::vector<Vec2>& position) {
  const std::ptrdiff_t bad = first_non_finite(std::span<const Vec2>(values));
  if (bad < 0) return;
  const std::size_t p = static_cast<std::size_t>(bad);
  const Vec2& v = values[p];
  fail(stage, name, std::isfinite(v.x()) ? v.y() : v.x(),
       "particle " + std::to_string(p) + ", position " + point(position[p]));
}

}  // namespace tide
