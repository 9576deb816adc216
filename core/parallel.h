#pragma once
// A thin layer over oneTBB. Every parallel loop in Tide goes through here, so the scheduling
// policy lives in one place: inside a TeamRegion (core/fork_join_team.h, open for each frame
// of a run) loops go to its spinning team, elsewhere to oneTBB tasks. Loops passed to
// parallel_for must write disjoint outputs per index; then results do not depend on the thread
// count. Reductions use parallel_sum/parallel_max, which combine fixed-size blocks in a fixed
// order, so they are bitwise reproducible too.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>
#include <vector>

#include <tbb/blocked_range.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include "core/fork_join_team.h"

namespace tide {

// Whether a fork-join costs only a few cache-line transfers here (a team is open on this
// thread), so that loops of a few microseconds may be worth splitting (on the 2-core VM one
// transfer is ~260 ns and a fork-join ~1-1.5 us; README, Method, "Parallelism").
inline bool cheap_fork_join() { return ForkJoinTeam::current() != nullptr; }

// Runs fn(i) for i in [0, n). Small loops run inline (no task overhead); so do loops started
// inside a team chunk. In a team the loop runs in chunks of `grain` indices.
template <class Fn>
void parallel_for(std::size_t n, Fn&& fn, std::size_t grain = 1024) {
  grain = std::max<std::size_t>(grain, 1);
  if (n <= grain || ForkJoinTeam::inside_chunk()) {
    for (std::size_t i = 0; i < n; ++i) fn(i);
    return;
  }
  if (ForkJoinTeam* team = ForkJoinTeam::current()) {
    team->for_each_chunk((n + grain - 1) / grain, [&](std::size_t chunk) {
      for (std::size_t i = chunk * grain, end = std::min(n, i + grain); i < end; ++i) fn(i);
    });
    return;
  }
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, grain),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      for (std::size_t i = r.begin(); i != r.end(); ++i) fn(i);
                    });
}

// Whether parallel_invoke called here would run its two pieces side by side.
inline bool invoke_runs_side_by_side() {
  const ForkJoinTeam* team = ForkJoinTeam::current();
  return team != nullptr && team->size() == 2 && !ForkJoinTeam::inside_chunk();
}

// Runs first() and second(), two pieces of work that share no output. In a team of exactly two
// threads, side by side: each on its own thread, every parallel loop inside it running inline
// on that thread (for pieces that split poorly loop by loop but are independent of each other).
// Otherwise one after the other, each splitting its own loops over all threads, which more
// threads use better than two pieces can. The results are the same either way.
template <class First, class Second>
void parallel_invoke(First&& first, Second&& second) {
  if (invoke_runs_side_by_side()) {
    parallel_for(2, [&](std::size_t k) { k == 0 ? first() : second(); }, 1);
  } else {
    first();
    second();
  }
}

// Runs side(0) and side(1) at once, one on each thread of the team this thread leads, each from
// start to end (they may meet through a ThreadPair, core/thread_pair.h, so each must run on its
// own thread, and neither may throw). Only in a team of exactly two whose helper is running;
// otherwise returns false without running anything.
template <class Side>
bool run_on_thread_pair(Side&& side) {
  ForkJoinTeam* team = ForkJoinTeam::current();
  if (team == nullptr || team->size() != 2 || !team->helpers_running()) return false;
  team->for_each_chunk(2, [&](std::size_t k) { side(static_cast<int>(k)); });
  return true;
}

// Deterministic reduction over fixed blocks of `block` indices: block_value(begin, end) gives
// each block's partial result and the partials are combined in block order, independent of
// which thread computed them. Below `parallel_from` indices one thread does all the blocks
// (by default ~16k values, where spawning tasks costs more than it saves for a cheap body),
// unless a team makes the fork-join cheap.
template <class T, class BlockFn, class Combine>
T reduce_blocks_ordered(std::size_t n, T identity, BlockFn&& block_value, Combine&& combine,
                        std::size_t block = 4096, std::size_t parallel_from = 16384) {
  const std::size_t blocks = (n + block - 1) / block;
  if (blocks <= 1) return n == 0 ? identity : combine(identity, block_value(std::size_t{0}, n));
  std::vector<T> partial(blocks, identity);
  parallel_for(
      blocks,
      [&](std::size_t b) { partial[b] = block_value(b * block, std::min(n, (b + 1) * block)); },
      n < parallel_from && !cheap_fork_join() ? blocks : 1);
  T total = identity;
  for (const T& p : partial) total = combine(total, p);
  return total;
}

template <class T, class Fn, class Combine>
T parallel_reduce_ordered(std::size_t n, T identity, Fn&& value, Combine&& combine,
                          std::size_t block = 4096) {
  return reduce_blocks_ordered(
      n, identity,
      [&](std::size_t begin, std::size_t end) {
        T acc = identity;
        for (std::size_t i = begin; i < end; ++i) acc = combine(acc, value(i));
        return acc;
      },
      combine, block);
}

// Sum of value(i) over [begin, end): four interleaved partial sums (combined in a fixed order)
// keep the additions off one latency chain.
template <class Fn>
double block_sum(std::size_t begin, std::size_t end, Fn&& value) {
  double s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0;
  std::size_t i = begin;
  for (; i + 4 <= end; i += 4) {
    s0 += value(i);
    s1 += value(i + 1);
    s2 += value(i + 2);
    s3 += value(i + 3);
  }
  for (; i < end; ++i) s0 += value(i);
  return (s0 + s1) + (s2 + s3);
}

// Sum of value(i) over [0, n), block_sum over fixed blocks combined in order: the order never
// depends on threads.
template <class Fn>
double parallel_sum(std::size_t n, Fn&& value, std::size_t block = 4096,
                    std::size_t parallel_from = 16384) {
  return reduce_blocks_ordered(
      n, 0.0, [&](std::size_t begin, std::size_t end) { return block_sum(begin, end, value); },
      [](double a, double b) { return a + b; }, block, parallel_from);
}

template <class Fn>
double parallel_max(std::size_t n, double identity, Fn&& value) {
  return parallel_reduce_ordered(n, identity, value,
                                 [](double a, double b) { return a > b ? a : b; });
}

// The skeleton of the collects below: fixed blocks of [0, n) are counted in parallel
// (count(begin, end)), their offsets summed, and each block's kept indices written from its
// offset in parallel (write(begin, end, out) returns nothing), so the result is the same at any
// thread count.
template <class Index, class Count, class Write>
std::vector<Index> collect_in_blocks(std::size_t n, std::size_t block, Count&& count,
                                     Write&& write) {
  const std::size_t blocks = (n + block - 1) / block;
  std::vector<std::size_t> offset(blocks + 1, 0);
  parallel_for(blocks, [&](std::size_t b) {
    offset[b + 1] = count(b * block, std::min(n, (b + 1) * block));
  }, 1);
  for (std::size_t b = 0; b < blocks; ++b) offset[b + 1] += offset[b];
  std::vector<Index> out(offset[blocks]);
  parallel_for(blocks, [&](std::size_t b) {
    write(b * block, std::min(n, (b + 1) * block), out.data() + offset[b]);
  }, 1);
  return out;
}

// The indices i in [0, n) with keep(i), in increasing order.
template <class Index, class Keep>
std::vector<Index> parallel_collect(std::size_t n, Keep&& keep, std::size_t block = 16384) {
  return collect_in_blocks<Index>(
      n, block,
      [&](std::size_t begin, std::size_t end) {
        std::size_t count = 0;
        for (std::size_t i = begin; i < end; ++i) count += keep(i) ? 1 : 0;
        return count;
      },
      [&](std::size_t begin, std::size_t end, Index* out) {
        for (std::size_t i = begin; i < end; ++i)
          if (keep(i)) *out++ = static_cast<Index>(i);
      });
}

// parallel_collect for a byte array: the indices i in [0, n) with marks[i] != 0, in increasing
// order. It skips eight zero bytes at a time, so a sparse array (a band of marks around the
// liquid) costs a fraction of a pass (the extrapolation's first front on the water drop, 80,400
// faces: 13 us, against 46 us through parallel_collect).
template <class Index>
std::vector<Index> parallel_collect_marked(const std::uint8_t* marks, std::size_t n,
                                           std::size_t block = 16384) {
  // emit(i) for every marked i in [begin, end), in order.
  auto scan = [marks](std::size_t begin, std::size_t end, auto&& emit) {
    std::size_t i = begin;
    for (; i + 8 <= end; i += 8) {
      std::uint64_t word;
      std::memcpy(&word, marks + i, sizeof(word));
      if (word == 0) continue;
      for (std::size_t k = i; k < i + 8; ++k)
        if (marks[k] != 0) emit(k);
    }
    for (; i < end; ++i)
      if (marks[i] != 0) emit(i);
  };
  return collect_in_blocks<Index>(
      n, block,
      [&](std::size_t begin, std::size_t end) {
        std::size_t count = 0;
        scan(begin, end, [&](std::size_t) { ++count; });
        return count;
      },
      [&](std::size_t begin, std::size_t end, Index* out) {
        scan(begin, end, [&](std::size_t i) { *out++ = static_cast<Index>(i); });
      });
}

// Limits oneTBB to `threads` workers while alive (0 = all cores).
class ThreadLimit {
 public:
  explicit ThreadLimit(int threads) {
    if (threads > 0) {
      control_ = std::make_unique<tbb::global_control>(
          tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
    }
  }

 private:
  std::unique_ptr<tbb::global_control> control_;
};

}  // namespace tide
