#pragma once
// Marker particles as a structure of arrays: one entry per particle in each member.

#include <vector>

#include "core/types.h"

namespace tide {

struct Particles {
  std::vector<Vec2> position;  // world space [m]
  std::vector<Vec2> velocity;  // [m/s]

  std::size_t size() const { return position.size(); }
  bool empty() const { return position.empty(); }
  void resize(std::size_t n) {
    position.resize(n, Vec2::Zero());
    velocity.resize(n, Vec2::Zero());
  }
  void push_back(const Vec2& x, const Vec2& v) {
    position.push_back(x);
    velocity.push_back(v);
  }
  // Returns the slack push_back left (up to half the arrays) once seeding is done.
  void shrink_to_fit() {
    position.shrink_to_fit();
    velocity.shrink_to_fit();
  }
};

}  // namespace tide
