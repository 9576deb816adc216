#pragma once
// Basic types shared by every Tide library.
//
// Units: every field is SI and in world space: positions in m, velocities in m/s, time in s,
// density in kg/m^3, dynamic viscosity in Pa*s, pressure in Pa (per metre of depth in 2D).

#include <Eigen/Core>
#include <cstdint>

namespace tide {

using Vec2 = Eigen::Vector2d;
using Mat2 = Eigen::Matrix2d;
using Index = std::int32_t;

// Flat ids into a grid's cells, faces and nodes. Fields are plain vectors indexed by these.
using CellId = Index;
using FaceId = Index;
using NodeId = Index;
inline constexpr Index kNoCell = -1;

// Direction of a face's normal (the velocity component stored on it).
enum class Axis : std::uint8_t { kX = 0, kY = 1 };
inline int axis_index(Axis a) { return static_cast<int>(a); }

// An axis-aligned box [min, max] in world space.
struct Box2 {
  Vec2 min = Vec2::Zero();
  Vec2 max = Vec2::Zero();
  Vec2 size() const { return max - min; }
  bool contains(const Vec2& x) const {
    return x.x() >= min.x() && x.x() <= max.x() && x.y() >= min.y() && x.y() <= max.y();
  }
};

}  // namespace tide
