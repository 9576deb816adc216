#include "core/collider.h"

#include <algorithm>
#include <cmath>

namespace tide {

RigidPose collider_pose(const ColliderMotion& m, double t) {
  RigidPose pose;
  if (m.path.empty()) {
    pose.offset = m.velocity * t;
    pose.angle = m.angular_velocity * t;
    pose.velocity.velocity = m.velocity;
    pose.velocity.angular = m.angular_velocity;
    if (m.oscillation) {
      const Oscillation& o = *m.oscillation;
      const double omega = 2.0 * M_PI / o.period, arg = omega * t + o.phase;
      const double sin_arg = std::sin(arg), rate = omega * std::cos(arg);
      pose.offset += o.amplitude * sin_arg;
      pose.angle += o.angle * sin_arg;
      pose.velocity.velocity += o.amplitude * rate;
      pose.velocity.angular += o.angle * rate;
    }
  } else {
    const std::vector<Keyframe>& k = m.path;
    if (t <= k.front().time || k.size() == 1) {
      const Keyframe& f = t <= k.front().time ? k.front() : k.back();
      pose.offset = f.offset;
      pose.angle = f.angle;
      // At rest before the first keyframe; from the first keyframe on, its segment's velocity.
      if (k.size() > 1 && t == k.front().time) {
        const double span = k[1].time - k[0].time;
        pose.velocity.velocity = (k[1].offset - k[0].offset) / span;
        pose.velocity.angular = (k[1].angle - k[0].angle) / span;
      }
    } else if (t >= k.back().time) {
      pose.offset = k.back().offset;
      pose.angle = k.back().angle;
    } else {
      // The segment [k[i], k[i+1]) holding t.
      const auto it = std::upper_bound(k.begin(), k.end(), t,
                                       [](double time, const Keyframe& f) { return time < f.time; });
      const Keyframe& b = *it;
      const Keyframe& a = *(it - 1);
      const double span = b.time - a.time;
      const double s = (t - a.time) / span;
      pose.offset = a.offset + s * (b.offset - a.offset);
      pose.angle = a.angle + s * (b.angle - a.angle);
      pose.velocity.velocity = (b.offset - a.offset) / span;
      pose.velocity.angular = (b.angle - a.angle) / span;
    }
  }
  pose.velocity.center = m.rotation_center + pose.offset;
  return pose;
}

RigidSpeedBound collider_speed_bound(const ColliderMotion& m, double t0, double t1) {
  const RigidPose now = collider_pose(m, t0);
  RigidSpeedBound bound{now.velocity.velocity.norm(), std::abs(now.velocity.angular)};
  if (m.path.empty()) {
    if (m.oscillation) {
      const Oscillation& o = *m.oscillation;
      const double omega = 2.0 * M_PI / o.period;
      bound.linear = std::max(bound.linear, m.velocity.norm() + o.amplitude.norm() * omega);
      bound.angular =
          std::max(bound.angular, std::abs(m.angular_velocity) + std::abs(o.angle) * omega);
    }
    return bound;
  }
  const std::vector<Keyframe>& k = m.path;
  for (std::size_t i = 0; i + 1 < k.size(); ++i) {
    if (!(k[i].time < t1 && k[i + 1].time > t0)) continue;  // the segment is outside
    const double span = k[i + 1].time - k[i].time;
    bound.linear = std::max(bound.linear, (k[i + 1].offset - k[i].offset).norm() / span);
    bound.angular = std::max(bound.angular, std::abs(k[i + 1].angle - k[i].angle) / span);
  }
  return bound;
}

Shape collider_shape_at(const Collider& c, double t) {
  if (c.motion.is_static()) return c.shape;
  const RigidPose pose = collider_pose(c.motion, t);
  return c.shape.moved(pose.offset, pose.angle, c.motion.rotation_center);
}

}  // namespace tide
