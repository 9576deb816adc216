// Rigid motion of colliders (core/collider.h), moved shapes and the particle arrays' add/remove.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <utility>

#include "core/collider.h"
#include "core/particles.h"

namespace tide {
namespace {

TEST(ColliderPose, ConstantVelocitiesTranslateAndTurnAboutTheTravellingCentre) {
  ColliderMotion m;
  m.velocity = Vec2(0.5, -0.25);
  m.angular_velocity = 2.0;
  m.rotation_center = Vec2(1.0, 1.0);
  const RigidPose p = collider_pose(m, 0.5);
  EXPECT_EQ(p.offset, Vec2(0.25, -0.125));
  EXPECT_EQ(p.angle, 1.0);
  EXPECT_EQ(p.velocity.center, Vec2(1.25, 0.875));
  // v_s(x) = v + w perp(x - c): at c + (1, 0) it is v + (0, 2).
  EXPECT_EQ(p.velocity.at(Vec2(2.25, 0.875)), Vec2(0.5, 1.75));
}

TEST(ColliderPose, KeyframedPathIsPiecewiseLinearAndHeldOutsideItsTimes) {
  ColliderMotion m;
  m.path = {{1.0, Vec2(0, 0), 0.0}, {2.0, Vec2(1, 0), 0.5}, {4.0, Vec2(1, 2), -0.5}};
  const RigidPose before = collider_pose(m, 0.5);
  EXPECT_EQ(before.offset, Vec2(0, 0));
  EXPECT_EQ(before.velocity.velocity, Vec2(0, 0));
  const RigidPose mid = collider_pose(m, 1.5);
  EXPECT_EQ(mid.offset, Vec2(0.5, 0));
  EXPECT_EQ(mid.angle, 0.25);
  EXPECT_EQ(mid.velocity.velocity, Vec2(1, 0));
  EXPECT_EQ(mid.velocity.angular, 0.5);
  const RigidPose later = collider_pose(m, 3.0);
  EXPECT_EQ(later.offset, Vec2(1, 1));
  EXPECT_EQ(later.angle, 0.0);
  EXPECT_EQ(later.velocity.velocity, Vec2(0, 1));
  EXPECT_EQ(later.velocity.angular, -0.5);
  const RigidPose after = collider_pose(m, 9.0);
  EXPECT_EQ(after.offset, Vec2(1, 2));
  EXPECT_EQ(after.velocity.velocity, Vec2(0, 0));
}

// The oscillation's pose against its formula, and its velocity against the centred difference
// of the pose (the velocity is the pose's exact derivative), on top of constant velocities.
TEST(ColliderPose, AnOscillationAddsASineMotionWhoseVelocityIsItsDerivative) {
  ColliderMotion m;
  m.velocity = Vec2(0.2, 0.0);
  m.angular_velocity = -0.1;
  m.rotation_center = Vec2(1.0, 0.5);
  m.oscillation = Oscillation{.amplitude = Vec2(0.08, -0.02), .angle = 0.3, .period = 1.2,
                              .phase = 0.4};
  const double omega = 2.0 * M_PI / 1.2;
  for (const double t : {0.0, 0.13, 0.6, 1.7, 5.05}) {
    const RigidPose p = collider_pose(m, t);
    const double s = std::sin(omega * t + 0.4);
    EXPECT_NEAR((p.offset - (Vec2(0.2 * t, 0.0) + Vec2(0.08, -0.02) * s)).norm(), 0.0, 1e-15);
    EXPECT_NEAR(p.angle, -0.1 * t + 0.3 * s, 1e-15);
    const double dt = 1e-6;
    const RigidPose before = collider_pose(m, t - dt), after = collider_pose(m, t + dt);
    EXPECT_NEAR((p.velocity.velocity - (after.offset - before.offset) / (2 * dt)).norm(), 0.0,
                1e-8)
        << t;
    EXPECT_NEAR(p.velocity.angular, (after.angle - before.angle) / (2 * dt), 1e-8) << t;
    EXPECT_EQ(p.velocity.center, m.rotation_center + p.offset);
  }
  // With phase 0 it starts where it is written, at its fastest; it moves, so it is not static,
  // and an oscillation of no amplitude and no angle is.
  m = ColliderMotion{};
  m.oscillation = Oscillation{.amplitude = Vec2(0.05, 0.0), .period = 2.0};
  EXPECT_EQ(collider_pose(m, 0.0).offset, Vec2(0, 0));
  EXPECT_NEAR(collider_pose(m, 0.0).velocity.velocity.x(), 0.05 * M_PI, 1e-15);
  EXPECT_NEAR(collider_pose(m, 0.5).offset.x(), 0.05, 1e-15);
  EXPECT_FALSE(m.is_static());
  m.oscillation = Oscillation{.period = 2.0};
  EXPECT_TRUE(m.is_static());
}

// Bounds over an interval against the largest speeds sampled in it (1,001 samples).
TEST(ColliderSpeedBound, HoldsEverySpeedTheMotionReachesInTheInterval) {
  auto sampled = [](const ColliderMotion& m, double t0, double t1) {
    RigidSpeedBound most;
    for (int k = 0; k <= 1000; ++k) {
      const RigidPose p = collider_pose(m, t0 + (t1 - t0) * k / 1000.0);
      most.linear = std::max(most.linear, p.velocity.velocity.norm());
      most.angular = std::max(most.angular, std::abs(p.velocity.angular));
    }
    return most;
  };
  ColliderMotion constant;
  constant.velocity = Vec2(0.3, -0.4);
  constant.angular_velocity = -2.0;
  const RigidSpeedBound c = collider_speed_bound(constant, 1.0, 2.0);
  EXPECT_EQ(c.linear, 0.5);
  EXPECT_EQ(c.angular, 2.0);
  // An oscillation that starts at rest at a turning point (phase pi/2): its peak counts, A omega
  // on top of the constant velocity, not the 0.1 m/s it has at t0.
  ColliderMotion swing;
  swing.velocity = Vec2(0.1, 0.0);
  swing.oscillation = Oscillation{.amplitude = Vec2(0.2, 0.0), .angle = 0.5, .period = 0.2,
                                  .phase = M_PI / 2};
  const RigidSpeedBound s = collider_speed_bound(swing, 0.0, 1.0 / 60.0);
  EXPECT_NEAR(collider_pose(swing, 0.0).velocity.velocity.norm(), 0.1, 1e-15);
  EXPECT_NEAR(s.linear, 0.1 + 0.2 * 2 * M_PI / 0.2, 1e-12);
  EXPECT_NEAR(s.angular, 0.5 * 2 * M_PI / 0.2, 1e-12);
  const RigidSpeedBound reached = sampled(swing, 0.0, 0.2);
  EXPECT_GE(s.linear, reached.linear);
  EXPECT_GE(s.angular, reached.angular);
  EXPECT_GT(reached.linear, 0.99 * s.linear);  // a period reaches the peak
  // A path: every segment the interval overlaps, none outside it; at rest beyond the last.
  ColliderMotion path;
  path.path = {{0.0, Vec2(0, 0), 0.0}, {1.0, Vec2(0.1, 0), 0.0}, {1.5, Vec2(2.1, 0), 1.0},
               {3.0, Vec2(2.1, 0), 1.0}};
  EXPECT_NEAR(collider_speed_bound(path, 0.2, 0.9).linear, 0.1, 1e-15);
  EXPECT_EQ(collider_speed_bound(path, 0.2, 0.9).angular, 0.0);
  EXPECT_NEAR(collider_speed_bound(path, 0.9, 1.1).linear, 4.0, 1e-12);  // the fast one ahead
  EXPECT_NEAR(collider_speed_bound(path, 0.9, 1.1).angular, 2.0, 1e-12);
  EXPECT_EQ(collider_speed_bound(path, 1.5, 2.5).linear, 0.0);
  EXPECT_EQ(collider_speed_bound(path, 3.5, 4.0).linear, 0.0);
  for (const auto& [t0, t1] : {std::pair(0.0, 3.0), std::pair(0.95, 1.05), std::pair(1.2, 1.6)}) {
    const RigidSpeedBound b = collider_speed_bound(path, t0, t1), r = sampled(path, t0, t1);
    EXPECT_GE(b.linear, r.linear - 1e-12) << t0;
    EXPECT_GE(b.angular, r.angular - 1e-12) << t0;
  }
}

TEST(ShapeMoved, DistanceIsTheShapesDistanceAtThePulledBackPoint) {
  // A box turned by 90 degrees about (1, 0) and moved by (0, 1): the box [1, 2] x [0, 0.5]
  // becomes [0.5, 1] x [1, 2]; distances are exact (an isometry).
  const Shape box = Shape::box(Vec2(1, 0), Vec2(2, 0.5));
  const Shape moved = box.moved(Vec2(0, 1), M_PI / 2, Vec2(1, 0));
  const Shape expected = Shape::box(Vec2(0.5, 1), Vec2(1, 2));
  for (const Vec2& x : {Vec2(0.75, 1.5), Vec2(0, 0), Vec2(3, 3), Vec2(0.9, 1.1), Vec2(1.2, 2.4)})
    EXPECT_NEAR(moved.signed_distance(x), expected.signed_distance(x), 1e-14) << x.transpose();
  const Box2 b = *moved.bounds();
  EXPECT_NEAR(b.min.x(), 0.5, 1e-14);
  EXPECT_NEAR(b.max.y(), 2.0, 1e-14);
  // Inversion still swaps inside and outside.
  EXPECT_NEAR(moved.inverted().signed_distance(Vec2(0.75, 1.5)), 0.25, 1e-14);
}

TEST(ColliderShapeAt, AStaticColliderIsItsOwnShape) {
  const Collider c{Shape::circle(Vec2(1, 1), 0.5), ColliderMotion{}, BoundaryMaterial{}};
  EXPECT_EQ(collider_shape_at(c, 3.0).kind(), Shape::Kind::kCircle);
  Collider spinning = c;
  spinning.motion.velocity = Vec2(1, 0);
  EXPECT_NEAR(collider_shape_at(spinning, 0.5).signed_distance(Vec2(1.5, 1)), -0.5, 1e-15);
}

TEST(Particles, AppendAndKeepIfHandleEveryArrayInOrder) {
  Particles p;
  p.append({Vec2(0, 0), Vec2(1, 0), Vec2(2, 0), Vec2(3, 0)},
           {Vec2(0, 1), Vec2(1, 1), Vec2(2, 1), Vec2(3, 1)});
  ASSERT_EQ(p.size(), 4u);
  EXPECT_EQ(p.keep_if({1, 0, 1, 0}), 2u);
  ASSERT_EQ(p.size(), 2u);
  ASSERT_EQ(p.velocity.size(), 2u);
  EXPECT_EQ(p.position[1], Vec2(2, 0));
  EXPECT_EQ(p.velocity[1], Vec2(2, 1));
  p.resize(3);
  EXPECT_EQ(p.velocity[2], Vec2::Zero());
}

TEST(Particles, AppendAndKeepIfCarryTheAffineMatricesWhenEnabled) {
  Particles p;
  p.append({Vec2(0, 0), Vec2(1, 0), Vec2(2, 0)}, {Vec2(0, 1), Vec2(1, 1), Vec2(2, 1)});
  p.set_affine_enabled(true);
  ASSERT_EQ(p.affine.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) p.affine[i] = Mat2::Constant(static_cast<double>(i + 1));
  p.append({Vec2(3, 0)}, {Vec2(3, 1)});
  ASSERT_EQ(p.affine.size(), 4u);
  EXPECT_EQ(p.affine[3], Mat2::Zero());  // a new particle starts as a PIC particle
  EXPECT_EQ(p.keep_if({0, 1, 1, 1}), 1u);  // the number removed
  ASSERT_EQ(p.affine.size(), 3u);
  EXPECT_EQ(p.position[0], Vec2(1, 0));
  EXPECT_EQ(p.affine[0], Mat2::Constant(2.0));
  EXPECT_EQ(p.affine[1], Mat2::Constant(3.0));
  EXPECT_EQ(p.affine[2], Mat2::Zero());
  p.set_affine_enabled(false);
  EXPECT_TRUE(p.affine.empty());
  EXPECT_EQ(p.keep_if({1, 0, 0}), 2u);
  EXPECT_EQ(p.size(), 1u);
  EXPECT_TRUE(p.affine.empty());
}

}  // namespace
}  // namespace tide
