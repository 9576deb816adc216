// The `threads: 0` choice of tide run (apps/thread_choice.h) on made-up frame times: it probes
// one thread every `probe_every` frames, moves to it when it is clearly faster twice in a row,
// back to all cores when those are, and never touches a fixed thread count or a one-core
// machine.

#include "apps/thread_choice.h"

#include <gtest/gtest.h>

#include <utility>
#include <vector>

namespace tide {
namespace {

// Runs `frames` frames whose ms per substep is cost(threads, frame); the limits chosen, by frame
// (index 0 unused).
template <class Cost>
std::vector<int> run(ThreadChoice& choice, int frames, Cost cost) {
  std::vector<int> limits{-1};
  for (int f = 1; f <= frames; ++f) {
    const int limit = choice.next_frame();
    limits.push_back(limit);
    choice.record(4.0 * cost(limit == 0 ? 2 : limit, f), 4);
  }
  return limits;
}

TEST(ThreadChoice, AnIdleMachineStaysOnAllCoresAndProbesOnceAPeriod) {
  ThreadChoice choice(0, 2, 10);
  // The first frame pays for start-up: the first probe must not compare with it.
  const std::vector<int> limits =
      run(choice, 45, [](int threads, int f) { return (threads == 2 ? 1.0 : 1.6) * (f == 1 ? 8 : 1); });
  std::vector<int> want(46, 0);
  want[0] = -1;
  for (int f : {11, 21, 31, 41}) want[f] = 1;
  EXPECT_EQ(limits, want);
  EXPECT_EQ(choice.switches(), 0);
  EXPECT_EQ(choice.frames_on_one_thread(), 4);
}

TEST(ThreadChoice, ABusyMachineMovesToOneThreadAndBackWhenItIsIdleAgain) {
  ThreadChoice choice(0, 2, 10);
  // Busy from frame 14 to 34: two threads cost 2.0, one 1.2; idle otherwise (1.0 against 1.6).
  auto cost = [](int threads, int f) {
    const bool busy = f >= 14 && f < 35;
    return threads == 2 ? (busy ? 2.0 : 1.0) : (busy ? 1.2 : 1.6);
  };
  const std::vector<int> limits = run(choice, 60, cost);
  EXPECT_EQ(limits[11], 1) << "frame 11 probes one thread while idle: no switch";
  EXPECT_EQ(limits[12], 0);
  EXPECT_EQ(limits[21], 1) << "frame 21 probes one thread while busy: faster";
  EXPECT_EQ(limits[22], 1) << "and frame 22 confirms it";
  for (int f = 23; f <= 30; ++f) EXPECT_EQ(limits[f], 1) << f;
  EXPECT_EQ(limits[31], 0) << "frame 31 probes all cores, still busy: stays on one";
  EXPECT_EQ(limits[32], 1);
  EXPECT_EQ(limits[41], 0) << "frame 41 probes all cores, idle again";
  EXPECT_EQ(limits[42], 0) << "frame 42 confirms: back";
  for (int f = 43; f <= 50; ++f) EXPECT_EQ(limits[f], 0) << f;
  EXPECT_EQ(choice.switches(), 2);
}

TEST(ThreadChoice, OneFastProbeThatTheNextFrameDoesNotConfirmIsNoise) {
  ThreadChoice choice(0, 2, 10);
  const std::vector<int> limits = run(choice, 30, [](int threads, int f) {
    return threads == 2 ? 1.0 : (f == 11 ? 0.5 : 1.6);  // a lucky frame 11
  });
  EXPECT_EQ(limits[12], 1) << "frame 12 probes again";
  EXPECT_EQ(limits[13], 0) << "and it was slower: no switch";
  EXPECT_EQ(choice.switches(), 0);
}

TEST(ThreadChoice, ANoisyProbeWithinFifteenPercentDoesNotSwitch) {
  ThreadChoice choice(0, 2, 10);
  run(choice, 40, [](int threads, int) { return threads == 2 ? 1.0 : 0.9; });
  EXPECT_EQ(choice.switches(), 0);
}

TEST(ThreadChoice, AFixedThreadCountOrOneCoreIsNeverChanged) {
  for (const auto& [configured, cores] : {std::pair{2, 2}, std::pair{1, 2}, std::pair{0, 1}}) {
    ThreadChoice choice(configured, cores, 10);
    EXPECT_FALSE(choice.adaptive());
    const std::vector<int> limits = run(choice, 30, [](int threads, int) { return threads == 2 ? 5.0 : 1.0; });
    std::vector<int> want(31, 0);
    want[0] = -1;
    EXPECT_EQ(limits, want) << "the run's own limit applies";
    EXPECT_EQ(choice.switches(), 0);
  }
}

}  // namespace
}  // namespace tide
