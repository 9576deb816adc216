// The fork-join team behind core/parallel.h's loops inside a TeamRegion: every index once,
// reductions bitwise equal to the serial ones, exceptions carried to the caller, nesting safe,
// and no team where only one thread is allowed. A thread pair's handshakes order what the two
// sides write.

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <thread>
#include <cstdint>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "core/fork_join_team.h"
#include "core/parallel.h"
#include "core/thread_pair.h"

namespace tide {
namespace {

double term(std::size_t i) { return std::sin(0.001 * static_cast<double>(i)) / (1.0 + i); }

TEST(ForkJoinTeam, TwoThreadsOpenATeamAndOneThreadDoesNot) {
  {
    const ThreadLimit limit(2);
    const TeamRegion region;
    ASSERT_NE(ForkJoinTeam::current(), nullptr);
    EXPECT_EQ(ForkJoinTeam::current()->size(), 2);
    EXPECT_TRUE(cheap_fork_join());
    {
      const TeamRegion nested;  // the outer team serves
      EXPECT_EQ(ForkJoinTeam::current()->size(), 2);
    }
    EXPECT_NE(ForkJoinTeam::current(), nullptr);
  }
  EXPECT_EQ(ForkJoinTeam::current(), nullptr);
  const ThreadLimit limit(1);
  const TeamRegion region;
  EXPECT_EQ(ForkJoinTeam::current(), nullptr);
  EXPECT_FALSE(cheap_fork_join());
}

TEST(ForkJoinTeam, EveryIndexRunsExactlyOnceOverManyShortLoops) {
  const ThreadLimit limit(2);
  const TeamRegion region;
  std::vector<std::atomic<int>> hits(10007);
  // 20,000 loops of 2-7 chunks each, back to back: a helper that lagged a loop behind must never
  // run a chunk of the next one with the old body.
  for (int loop = 0; loop < 20000; ++loop) {
    const std::size_t n = 2 + static_cast<std::size_t>(loop % 6) * 1999;
    parallel_for(n, [&](std::size_t i) { hits[i].fetch_add(1, std::memory_order_relaxed); },
                 n / (2 + loop % 5) + 1);
    for (std::size_t i = 0; i < n; ++i) {
      ASSERT_EQ(hits[i].load(), 1) << "loop " << loop << " index " << i;
      hits[i].store(0);
    }
  }
}

// More chunks than one job can count (2^20 - 1): the leader runs them in rounds, and still
// every index exactly once.
TEST(ForkJoinTeam, ALoopOfMoreChunksThanAJobCountsRunsEveryIndexOnce) {
  const ThreadLimit limit(2);
  const TeamRegion region;
  const std::size_t n = (std::size_t{1} << 21) + 12345;
  std::vector<std::uint8_t> hits(n, 0);
  parallel_for(n, [&](std::size_t i) { ++hits[i]; }, 1);  // one chunk per index
  std::size_t wrong = 0;
  for (std::size_t i = 0; i < n; ++i) wrong += hits[i] != 1;
  EXPECT_EQ(wrong, 0u);
}

// Against plain loops: integer-valued terms sum exactly in any order, so a block dropped, taken
// twice or cut short changes the sum; the max and the kept indices are exact.
TEST(ForkJoinTeam, ReductionsAndCollectsEqualPlainLoops) {
  const std::size_t n = 100003;  // not a multiple of any block size used
  auto integer_term = [](std::size_t i) { return static_cast<double>((i * 7919) % 1000); };
  double sum = 0.0, max = -1.0;
  std::vector<int> kept;
  for (std::size_t i = 0; i < n; ++i) {
    sum += integer_term(i);
    max = std::max(max, term(i));
    if (term(i) > 1e-4) kept.push_back(static_cast<int>(i));
  }
  std::vector<std::uint8_t> marks(n, 0);
  std::vector<int> marked;
  for (std::size_t i = 0; i < n; i += 1 + i % 13) {
    marks[i] = 1;
    marked.push_back(static_cast<int>(i));
  }
  for (int threads : {1, 2}) {
    const ThreadLimit limit(threads);
    const TeamRegion region;
    for (std::size_t block : {std::size_t{512}, std::size_t{4096}, n + 1})
      EXPECT_EQ(parallel_sum(n, integer_term, block, 1), sum) << threads << " threads, block " << block;
    EXPECT_EQ(parallel_max(n, -1.0, term), max) << threads << " threads";
    EXPECT_EQ(parallel_collect<int>(n, [](std::size_t i) { return term(i) > 1e-4; }, 1000), kept);
    EXPECT_EQ(parallel_collect_marked<int>(marks.data(), n, 1000), marked) << threads << " threads";
  }
}

TEST(ForkJoinTeam, ReductionsAndCollectsAreBitwiseTheSerialOnes) {
  const std::size_t n = 100003;
  double serial_sum, serial_max;
  std::vector<int> serial_kept;
  {
    const ThreadLimit limit(1);
    serial_sum = parallel_sum(n, term, 512, 1);
    serial_max = parallel_max(n, -1.0, term);
    serial_kept = parallel_collect<int>(n, [](std::size_t i) { return term(i) > 1e-4; }, 1000);
  }
  const ThreadLimit limit(2);
  const TeamRegion region;
  for (int repeat = 0; repeat < 50; ++repeat) {
    EXPECT_EQ(parallel_sum(n, term, 512, 1), serial_sum);
    EXPECT_EQ(parallel_max(n, -1.0, term), serial_max);
    EXPECT_EQ(parallel_collect<int>(n, [](std::size_t i) { return term(i) > 1e-4; }, 1000),
              serial_kept);
  }
}

TEST(ForkJoinTeam, AnExceptionInAChunkReachesTheCallerAfterEveryChunkRan) {
  const ThreadLimit limit(2);
  const TeamRegion region;
  std::atomic<int> ran{0};
  EXPECT_THROW(parallel_for(64, [&](std::size_t i) {
                 ran.fetch_add(1);
                 if (i == 17 || i == 40) throw std::runtime_error("chunk failed");
               }, 1),
               std::runtime_error);
  EXPECT_EQ(ran.load(), 64);
  // The team still works afterwards.
  std::vector<int> out(1000, 0);
  parallel_for(out.size(), [&](std::size_t i) { out[i] = static_cast<int>(i); }, 10);
  for (std::size_t i = 0; i < out.size(); ++i) EXPECT_EQ(out[i], static_cast<int>(i));
}

TEST(ForkJoinTeam, LoopsStartedInsideAChunkRunInlineAndCorrectly) {
  auto row_value = [](std::size_t r) {
    return parallel_sum(5000, [&](std::size_t i) { return term(i + r); }, 256, 1);
  };
  std::vector<double> expect(40);
  {
    const ThreadLimit one(1);
    for (std::size_t r = 0; r < expect.size(); ++r) expect[r] = row_value(r);
  }
  const ThreadLimit limit(2);
  const TeamRegion region;
  std::vector<double> row_sum(expect.size(), 0.0);
  std::atomic<int> outside_chunk{0};
  parallel_for(row_sum.size(), [&](std::size_t r) {
    if (!ForkJoinTeam::inside_chunk() || cheap_fork_join()) outside_chunk.fetch_add(1);
    row_sum[r] = row_value(r);
  }, 1);
  EXPECT_EQ(outside_chunk.load(), 0);
  EXPECT_EQ(row_sum, expect);
  EXPECT_FALSE(ForkJoinTeam::inside_chunk());
}

TEST(ForkJoinTeam, ParallelInvokeRunsEachSideOnceWithItsLoopsInline) {
  // Two sides of unequal work, each with loops of its own: each side runs once and its loops
  // give the serial results, side by side in a team of two (each side a chunk: its loops
  // inline), one after the other without a team.
  std::vector<double> expect_a(3000), expect_b(700);
  for (std::size_t i = 0; i < expect_a.size(); ++i) expect_a[i] = term(i);
  for (std::size_t i = 0; i < expect_b.size(); ++i) expect_b[i] = 2.0 * term(i);
  for (int threads : {1, 2, 3}) {
    const ThreadLimit limit(threads);
    const TeamRegion region;
    // (the team has as many threads as are allowed and the machine has)
    const bool side_by_side =
        ForkJoinTeam::current() != nullptr && ForkJoinTeam::current()->size() == 2;
    if (threads == 2) { EXPECT_TRUE(side_by_side); }
    for (int repeat = 0; repeat < 200; ++repeat) {
      std::vector<double> a(expect_a.size(), 0.0), b(expect_b.size(), 0.0);
      std::atomic<int> ran_a{0}, ran_b{0};
      double sum_a = 0.0;
      parallel_invoke(
          [&] {
            ran_a.fetch_add(1);
            parallel_for(a.size(), [&](std::size_t i) { a[i] = term(i); }, 64);
            sum_a = parallel_sum(a.size(), [&](std::size_t i) { return a[i]; }, 256, 1);
          },
          [&] {
            ran_b.fetch_add(1);
            EXPECT_EQ(ForkJoinTeam::inside_chunk(), side_by_side);
            parallel_for(b.size(), [&](std::size_t i) { b[i] = 2.0 * term(i); }, 64);
          });
      ASSERT_EQ(ran_a.load(), 1);
      ASSERT_EQ(ran_b.load(), 1);
      ASSERT_EQ(a, expect_a);
      ASSERT_EQ(b, expect_b);
      ASSERT_EQ(sum_a, parallel_sum(expect_a.size(), [&](std::size_t i) { return expect_a[i]; }, 256, 1));
    }
  }
}

TEST(ForkJoinTeam, CollectMarkedGivesTheMarkedIndicesInOrderAtAnyThreadCount) {
  // Sparse and dense byte arrays of sizes around the eight-byte words and the blocks, against
  // a plain loop; marks of any non-zero value count.
  std::uint64_t state = 12345;
  auto next = [&] {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;  // a 64-bit LCG
    return state >> 33;
  };
  for (std::size_t n : {0, 1, 7, 8, 9, 63, 16383, 16384, 16385, 100003}) {
    for (unsigned percent : {0u, 1u, 30u, 100u}) {
      std::vector<std::uint8_t> marks(n);
      for (auto& m : marks)
        m = next() % 100 < percent ? static_cast<std::uint8_t>(1 + next() % 255) : 0;
      std::vector<int> want;
      for (std::size_t i = 0; i < n; ++i)
        if (marks[i] != 0) want.push_back(static_cast<int>(i));
      for (int threads : {1, 2}) {
        const ThreadLimit limit(threads);
        const TeamRegion region;
        EXPECT_EQ(parallel_collect_marked<int>(marks.data(), n, 1000), want)
            << "n " << n << ", " << percent << "%, " << threads << " threads";
      }
    }
  }
}

// Waits (up to ~10 s) until the team's helper has started, as a job of two sides needs.
bool helper_started() {
  for (int k = 0; k < 100000; ++k) {
    if (ForkJoinTeam::current()->helpers_running()) return true;
    std::this_thread::sleep_for(std::chrono::microseconds(100));
  }
  return false;
}

TEST(ThreadPair, RunsBothSidesAtOnceOnlyInATeamOfTwoWithItsHelperRunning) {
  {
    const ThreadLimit limit(1);
    const TeamRegion region;
    EXPECT_FALSE(run_on_thread_pair([](int) { ADD_FAILURE() << "ran without a team"; }));
  }
  const ThreadLimit limit(2);
  const TeamRegion region;
  ASSERT_NE(ForkJoinTeam::current(), nullptr);
  ASSERT_TRUE(helper_started());
  std::atomic<int> ran[2] = {0, 0};
  ThreadPair pair;
  // Each side waits for the other before it ends, so one thread could not run both.
  EXPECT_TRUE(run_on_thread_pair([&](int side) {
    ThreadPair::Side sync(pair, side);
    ran[side].fetch_add(1);
    sync.barrier();
  }));
  EXPECT_EQ(ran[0].load(), 1);
  EXPECT_EQ(ran[1].load(), 1);
}

TEST(ThreadPair, EachSideSeesWhatTheOtherWroteBeforeItsSignal) {
  // Known answer: a relay over 20,000 rounds. In each round side 0 writes a value and
  // signals, side 1 waits, reads it and writes back its square root, then both meet at a
  // barrier and side 0 checks the answer; a missing handshake shows up as a stale value.
  const ThreadLimit limit(2);
  const TeamRegion region;
  ASSERT_TRUE(helper_started());
  ThreadPair pair;
  std::vector<double> put(20000, -1.0), got(20000, -1.0);
  int wrong = 0;
  ASSERT_TRUE(run_on_thread_pair([&](int side) {
    ThreadPair::Side sync(pair, side);
    for (std::size_t k = 0; k < put.size(); ++k) {
      if (side == 0) {
        put[k] = static_cast<double>(k * k);
        sync.signal();
      } else {
        sync.wait();
        got[k] = std::sqrt(put[k]);
      }
      sync.barrier();
      if (side == 0 && got[k] != static_cast<double>(k)) ++wrong;
    }
  }));
  EXPECT_EQ(wrong, 0);
}

}  // namespace
}  // namespace tide
