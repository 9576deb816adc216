// The `threads: 0` choice of tide run (apps/thread_choice.h) on made-up frame times: it probes
// the other thread count now and then (less often after each lost probe), moves to it when it
// is clearly faster twice in a row, back to all cores when those are, and never touches a fixed
// thread count or a one-core machine.

#include "apps/thread_choice.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "apps/run_scene.h"
#include "apps/scene_config.h"
#include "text_util.h"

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

TEST(ThreadChoice, AnIdleMachineStaysOnAllCoresAndProbesLessAndLessOften) {
  ThreadChoice choice(0, 2, 10);
  // The first frame pays for start-up, and so does a probe's first (its warm-up): neither is
  // compared. Made 8 times dearer here, they would make a switch if they were.
  const std::vector<int> limits = run(choice, 200, [](int threads, int f) {
    const bool warm_up = f == 11 || f == 22;
    return (threads == 2 ? 1.0 : 1.6) * (f == 1 || warm_up ? 8 : 1);
  });
  std::vector<int> want(201, 0);
  want[0] = -1;
  // A probe is a warm-up frame and a judged one; it starts at frame 11, then after waits of
  // 10, 20 and (the cap, 4 periods) 40 frames after each lost probe.
  for (int f : {11, 12, 22, 23, 43, 44, 84, 85, 125, 126, 166, 167}) want[f] = 1;
  EXPECT_EQ(limits, want);
  EXPECT_EQ(choice.switches(), 0);
  EXPECT_EQ(choice.frames_on_one_thread(), 12);
}

TEST(ThreadChoice, ABusyMachineMovesToOneThreadAndBackWhenItIsIdleAgain) {
  ThreadChoice choice(0, 2, 10);
  // Busy from frame 14 to 49: two threads cost 2.0, one 1.2; idle otherwise (1.0 against 1.6).
  auto cost = [](int threads, int f) {
    const bool busy = f >= 14 && f < 50;
    return threads == 2 ? (busy ? 2.0 : 1.0) : (busy ? 1.2 : 1.6);
  };
  const std::vector<int> limits = run(choice, 80, cost);
  EXPECT_EQ(limits[11], 1) << "frames 11-12 probe one thread while idle: lost, next in 10";
  EXPECT_EQ(limits[12], 1);
  for (int f = 13; f <= 21; ++f) EXPECT_EQ(limits[f], 0) << f;
  EXPECT_EQ(limits[22], 1) << "frame 22, the probe's warm-up, while busy";
  EXPECT_EQ(limits[23], 1) << "frame 23: faster";
  EXPECT_EQ(limits[24], 1) << "frame 24 confirms it: switched, next probe in 10";
  for (int f = 25; f <= 33; ++f) EXPECT_EQ(limits[f], 1) << f;
  EXPECT_EQ(limits[34], 0) << "frames 34-35 probe all cores, still busy: lost, next in 20";
  EXPECT_EQ(limits[35], 0);
  for (int f = 36; f <= 54; ++f) EXPECT_EQ(limits[f], 1) << f;
  EXPECT_EQ(limits[55], 0) << "frames 55-57 probe all cores, idle again, and switch back";
  EXPECT_EQ(limits[56], 0);
  EXPECT_EQ(limits[57], 0);
  for (int f = 58; f <= 66; ++f) EXPECT_EQ(limits[f], 0) << f;
  EXPECT_EQ(limits[67], 1) << "the next probe, a period after the switch";
  EXPECT_EQ(choice.switches(), 2);
}

TEST(ThreadChoice, OneFastProbeThatTheNextFrameDoesNotConfirmIsNoise) {
  ThreadChoice choice(0, 2, 10);
  const std::vector<int> limits = run(choice, 30, [](int threads, int f) {
    return threads == 2 ? 1.0 : (f == 12 ? 0.5 : 1.6);  // a lucky frame 12
  });
  EXPECT_EQ(limits[13], 1) << "frame 13 judges again";
  EXPECT_EQ(limits[14], 0) << "and it was slower: no switch";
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

// stats.csv's `threads` column: 0 in frame 0 (no step), then the count each frame ran on; under
// `threads: 0` its frames on one thread are the ones the run's summary counts.
std::vector<int> threads_column(const std::filesystem::path& stats) {
  const std::vector<std::string> lines = testing::lines_of(testing::read_all(stats));
  EXPECT_FALSE(lines.empty());
  const std::vector<std::string> header = testing::split(lines.at(0), ',');
  EXPECT_EQ(header.back(), "threads");
  std::vector<int> column;
  for (std::size_t r = 1; r < lines.size(); ++r)
    column.push_back(std::stoi(testing::split(lines[r], ',').back()));
  return column;
}

TEST(ThreadChoice, StatsCsvNamesTheThreadCountOfEveryFrame) {
  const std::filesystem::path root =
      std::filesystem::temp_directory_path() /
      ("tide_threads_column_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()));
  std::filesystem::remove_all(root);
  const std::string scene = std::string(TIDE_SOURCE_DIR) + "/configs/dam_break.yaml";
  const int frames = 12;
  auto run = [&](const std::string& name, int threads, int probe_every) {
    SceneConfig config = load_scene_config(
        scene, {"domain.resolution=[32,32]", "threads=" + std::to_string(threads),
                "time.frames=" + std::to_string(frames), "output.particle_format=none",
                "output.dir=" + (root / name).string()});
    std::ostringstream log;
    RunOptions options;
    options.quiet = true;
    options.thread_probe_every = probe_every;
    return run_scene(config, options, log);
  };

  run("one", 1, ThreadChoice::kDefaultProbeEvery);
  const std::vector<int> one = threads_column(root / "one" / "stats.csv");
  ASSERT_EQ(one.size(), static_cast<std::size_t>(frames + 1));
  EXPECT_EQ(one[0], 0);
  for (int f = 1; f <= frames; ++f) EXPECT_EQ(one[f], 1) << "frame " << f;

  // Adaptive, probing often: every frame on all cores or on one, and as many on one as the
  // summary says (on a one-core machine, all of them and none counted as a switch).
  const RunSummary adaptive = run("adaptive", 0, 3);
  const std::vector<int> counts = threads_column(root / "adaptive" / "stats.csv");
  ASSERT_EQ(counts.size(), static_cast<std::size_t>(frames + 1));
  EXPECT_EQ(counts[0], 0);
  int cores = 0, on_one = 0;
  for (int f = 1; f <= frames; ++f) cores = std::max(cores, counts[f]);
  for (int f = 1; f <= frames; ++f) {
    EXPECT_TRUE(counts[f] == 1 || counts[f] == cores) << "frame " << f << ": " << counts[f];
    on_one += counts[f] == 1 && cores > 1;
  }
  EXPECT_EQ(on_one, adaptive.frames_on_one_thread);
  if (cores > 1) {
    EXPECT_GE(on_one, 1) << "probes every 3 frames from frame " << ThreadChoice::kFirstProbe;
  }
  std::filesystem::remove_all(root);
}

}  // namespace
}  // namespace tide
