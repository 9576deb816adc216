// Results do not depend on the thread count: every particle position and velocity after 60
// frames is bitwise the same at 1, 2 and 3 threads (no reduction whose order depends on
// scheduling, no atomics in the transfers).

#include <gtest/gtest.h>

#include "core/parallel.h"
#include "scenes/scene_test_util.h"

namespace tide {
namespace {

Particles run_with_threads(const std::string& scene, int threads, int frames) {
  ThreadLimit limit(threads);
  Simulation sim(testing::bundled_scene(scene));
  for (int f = 0; f < frames; ++f) sim.advance_frame();
  return sim.state().particles;
}

class Determinism : public ::testing::TestWithParam<const char*> {};

TEST_P(Determinism, SixtyFramesAreBitwiseIdenticalAtOneTwoAndThreeThreads) {
  const Particles one = run_with_threads(GetParam(), 1, 60);
  for (int threads : {2, 3}) {
    const Particles other = run_with_threads(GetParam(), threads, 60);
    ASSERT_EQ(other.size(), one.size());
    std::size_t differing = 0;
    for (std::size_t i = 0; i < one.size(); ++i)
      if (one.position[i] != other.position[i] || one.velocity[i] != other.velocity[i])
        ++differing;
    EXPECT_EQ(differing, 0u) << threads << " threads";
  }
}

INSTANTIATE_TEST_SUITE_P(SeedScenes, Determinism, ::testing::Values("dam_break", "water_drop"),
                         [](const auto& info) { return std::string(info.param); });

}  // namespace
}  // namespace tide
