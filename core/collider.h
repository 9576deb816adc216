#pragma once
// Colliders: a shape, how it moves, and what its surface does to the fluid sliding along it.
//
// Motion is rigid. Either prescribed velocities, constant in time: the shape translates at
// `velocity` and turns at `angular_velocity` about `rotation_center` (which travels with it),
// plus an optional oscillation (offset A sin(2 pi t / T + phase), angle theta sin(same): a
// wave maker's paddle or a shaken tank, smooth where keyframes are piecewise linear); or a
// keyframed path: offset and angle given at increasing times and linear in between (held
// before the first and after the last keyframe). At time t the pose is (offset d(t), angle
// a(t)) and a point x0 of the shape as written lands at
//   x = c + R(a) (x0 - c) + d,       c = rotation_center,
// with the velocity of the solid at x
//   v_s(x) = d'(t) + a'(t) * perp(x - c - d),   perp(r) = (-r_y, r_x).

#include <optional>
#include <vector>

#include "core/shapes.h"
#include "core/types.h"

namespace tide {

// How the tangential fluid velocity at a solid is treated (solvers/solid_boundary.h).
enum class SlipCondition {
  kFree,  // the friction law of the seed's Eq. (10) with the surface's friction coefficient
  kNo,    // no-slip: the tangential velocity relative to the solid is removed
  kWallLaw,  // domain walls only: the wall stress of Spalding's law of the wall
             // (solvers/wall_law.h) instead of the friction law
};

struct BoundaryMaterial {
  // lambda of the seed's Eq. (10), >= 0 or infinity; absent: the scene's boundary.friction.
  std::optional<double> friction;
  SlipCondition slip = SlipCondition::kFree;
};

struct Keyframe {
  double time = 0.0;           // [s]
  Vec2 offset = Vec2::Zero();  // translation [m]
  double angle = 0.0;          // [rad], counterclockwise about rotation_center
};

// A sinusoidal motion: offset amplitude sin(omega t + phase), angle angle sin(omega t + phase),
// omega = 2 pi / period. With phase 0 the shape starts where it is written, at its fastest.
struct Oscillation {
  Vec2 amplitude = Vec2::Zero();  // [m]
  double angle = 0.0;             // [rad], counterclockwise about rotation_center
  double period = 1.0;            // [s], > 0
  double phase = 0.0;             // [rad]

  bool moves() const { return amplitude != Vec2::Zero() || angle != 0.0; }
};

struct ColliderMotion {
  Vec2 velocity = Vec2::Zero();      // [m/s]
  double angular_velocity = 0.0;     // [rad/s], counterclockwise
  Vec2 rotation_center = Vec2::Zero();  // [m], where the shape is written (moves with it)
  std::optional<Oscillation> oscillation;  // added to the constant velocities' motion
  std::vector<Keyframe> path;        // non-empty: the keyframed path (velocities must be 0)

  bool is_static() const {
    return path.empty() && velocity == Vec2::Zero() && angular_velocity == 0.0 &&
           !(oscillation && oscillation->moves());
  }
};

// The solid's rigid velocity field at one time: v_s(x) = velocity + angular * perp(x - center).
struct RigidVelocity {
  Vec2 velocity = Vec2::Zero();  // of the point `center` [m/s]
  double angular = 0.0;          // [rad/s]
  Vec2 center = Vec2::Zero();    // current position of the rotation centre [m]
  Vec2 at(const Vec2& x) const {
    const Vec2 r = x - center;
    return velocity + angular * Vec2(-r.y(), r.x());
  }
};

struct Collider {
  Shape shape;  // where it is at offset 0, angle 0
  ColliderMotion motion;
  BoundaryMaterial material;
};

struct RigidPose {
  Vec2 offset = Vec2::Zero();
  double angle = 0.0;
  RigidVelocity velocity;
};

// Pose and velocity of `motion` at time t [s]. On a keyframe the velocity is that of the segment
// that starts there.
RigidPose collider_pose(const ColliderMotion& motion, double t);

// Bounds over a time interval of a motion's speeds: `linear` of |d'(t)| (the rotation centre's
// speed), `angular` of |a'(t)|.
struct RigidSpeedBound {
  double linear = 0.0;   // [m/s]
  double angular = 0.0;  // [rad/s]
};

// The speeds `motion` can reach in [t0, t1] (t0 <= t1), at least those at t0: what paces a
// substep that starts at t0 and ends by t1 (a substep paced by the speed at its start alone let
// an oscillation that starts at a turning point, at rest, cross five cells in one step). An
// oscillation counts at its peak, A omega and theta omega on top of the constant velocities;
// a path, each segment that overlaps the interval.
RigidSpeedBound collider_speed_bound(const ColliderMotion& motion, double t0, double t1);

// The collider's shape where it is at time t.
Shape collider_shape_at(const Collider& collider, double t);

}  // namespace tide
