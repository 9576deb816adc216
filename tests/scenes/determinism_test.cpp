// Results do not depend on the thread count: every particle position and velocity (and APIC's
// affine matrix) after 60 frames is bitwise the same at 1, 2 and 3 threads, and with the count
// changing from frame to frame (no reduction whose order depends on scheduling, no atomics in
// the transfers).

#include <gtest/gtest.h>

#include <algorithm>
#include <optional>
#include <string>
#include <vector>

#include "core/parallel.h"
#include "scenes/scene_test_util.h"

namespace tide {
namespace {

// "SCENE" or "SCENE+apic" (the scene with method.transfer=apic). Frame f runs on
// threads_of(f) threads.
template <class ThreadsOf>
Particles run_with_threads(const std::string& name, ThreadsOf threads_of, int frames) {
  const std::size_t plus = name.find('+');
  const std::string scene = name.substr(0, plus);
  std::vector<std::string> overrides;
  if (plus != std::string::npos) overrides.push_back("method.transfer=" + name.substr(plus + 1));
  std::optional<Simulation> sim_storage;
  {
    ThreadLimit limit(threads_of(0));  // the seeding and the initial state too
    sim_storage.emplace(testing::bundled_scene(scene, overrides));
  }
  Simulation& sim = *sim_storage;
  for (int f = 0; f < frames; ++f) {
    ThreadLimit limit(threads_of(f));
    sim.advance_frame();
  }
  return sim.state().particles;
}

std::size_t differing(const Particles& one, const Particles& other) {
  EXPECT_EQ(other.size(), one.size());
  EXPECT_EQ(other.affine.size(), one.affine.size());
  if (other.size() != one.size() || other.affine.size() != one.affine.size()) return one.size();
  std::size_t n = 0;
  for (std::size_t i = 0; i < one.size(); ++i)
    if (one.position[i] != other.position[i] || one.velocity[i] != other.velocity[i] ||
        (one.has_affine() && one.affine[i] != other.affine[i]))
      ++n;
  return n;
}

class Determinism : public ::testing::TestWithParam<const char*> {};

TEST_P(Determinism, SixtyFramesAreBitwiseIdenticalAtOneTwoAndThreeThreads) {
  const Particles one = run_with_threads(GetParam(), [](int) { return 1; }, 60);
  for (int threads : {2, 3})
    EXPECT_EQ(differing(one, run_with_threads(GetParam(), [&](int) { return threads; }, 60)), 0u)
        << threads << " threads";
  // What tide run's `threads: 0` does on a busy machine (apps/thread_choice.h): the thread
  // count changes between frames, here every frame, without changing a bit.
  EXPECT_EQ(differing(one, run_with_threads(GetParam(), [](int f) { return 1 + f % 2; }, 60)), 0u)
      << "alternating 1 and 2 threads";
}

INSTANTIATE_TEST_SUITE_P(SeedScenes, Determinism,
                         ::testing::Values("dam_break", "water_drop", "dam_break+apic"),
                         [](const auto& info) {
                           std::string name = info.param;
                           std::replace(name.begin(), name.end(), '+', '_');
                           return name;
                         });

}  // namespace
}  // namespace tide
