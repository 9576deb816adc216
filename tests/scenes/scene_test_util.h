#pragma once
// Helpers for whole-scene tests: load a bundled scene with overrides and run it frame by frame.

#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "apps/scene_config.h"
#include "apps/simulation.h"

namespace tide::testing {

inline SceneConfig bundled_scene(const std::string& name,
                                 const std::vector<std::string>& overrides = {}) {
  return load_scene_config(std::string(TIDE_SOURCE_DIR) + "/configs/" + name + ".yaml", overrides);
}

// The resting pools' bound on spurious speed: 5% of sqrt(g h), the speed of a gravity wave one
// cell deep (h the cell's width).
inline double resting_pool_speed_bound(const SceneConfig& config) {
  const double dx = config.grid.domain.size().x() / config.grid.resolution[0];
  return 0.05 * std::sqrt(config.step.gravity.norm() * dx);
}

// The furthest x of the liquid within `band` [m] of the floor: the surge front of a dam break.
inline double front_position(const Particles& p, double floor, double band) {
  double front = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.position[i].y() < floor + band) front = std::max(front, p.position[i].x());
  return front;
}

}  // namespace tide::testing
