#pragma once
// A fork-join team for short loops: while a TeamRegion is open on a thread, the parallel loops
// that thread starts (core/parallel.h) hand their chunks to the team instead of spawning oneTBB
// tasks.
//
// Why: a substep of the seed's scenes runs some forty loops of 10-300 us each (transfers,
// sweeps, vector passes). A oneTBB parallel_for per loop costs several microseconds of task
// hand-off, and an idle worker that fell asleep between loops takes tens of microseconds to
// wake, so two threads barely paid at 200^2. A region instead starts its helpers once, as oneTBB
// tasks (they count against the thread limit like any other), and they spin beside the leader
// until the region closes, so handing over a loop costs a few cache-line transfers. A region
// lives as long as a frame, so nothing spins outside the simulation.
//
// Chunks are claimed dynamically, the leader taking them from the front of the range and the
// helpers from the back, so each thread tends to work on the same part of the data in every
// loop and finds it in its own cache (measured on the water drop's first 120 frames at 2
// threads: 5.3-6.1 ms per substep against 6.0-6.9 claiming all from the front). A helper that
// has not started yet (or never starts, e.g. with one thread allowed) leaves its share to the
// leader, so a loop never waits for a thread that is not there. Which thread runs which chunk changes from run to run, so callers keep results
// independent of it: chunks write disjoint data, reductions combine per-chunk partials in
// order (parallel.h does both).

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <memory>
#include <mutex>
#include <type_traits>

#include <tbb/task_group.h>

namespace tide {

class ForkJoinTeam {
 public:
  // The team the calling thread leads, if it leads one and is not itself running a chunk;
  // nullptr otherwise (then loops use oneTBB or run inline).
  static ForkJoinTeam* current();
  // Whether the calling thread is running a team chunk (loops started there run inline).
  static bool inside_chunk();

  // Runs fn(chunk) for every chunk in [0, chunks) across the team and returns when all are
  // done. An exception thrown by a chunk is rethrown here once every chunk has finished (the
  // first one thrown; the other chunks still run).
  template <class Fn>
  void for_each_chunk(std::size_t chunks, Fn&& fn) {
    using F = std::remove_reference_t<Fn>;
    run_job(chunks, [](void* context, std::size_t chunk) { (*static_cast<F*>(context))(chunk); },
            const_cast<void*>(static_cast<const void*>(&fn)));
  }

  int size() const { return 1 + helpers_; }
  // Whether every helper has started and will take its share of the next job (until the region
  // closes). Until then a job may run on the leader alone.
  bool helpers_running() const { return running_helpers_.load() == helpers_; }

 private:
  friend class TeamRegion;
  using Call = void (*)(void*, std::size_t);

  explicit ForkJoinTeam(int helpers) : helpers_(helpers) {}
  void run_job(std::size_t chunks, Call call, void* context);
  void help();                             // a helper's loop, until stop_
  // Runs one chunk of `job` if one is left: the first unclaimed one, or the last (from_back).
  bool claim_and_run(std::uint64_t job, bool from_back);
  void run_chunk(Call call, void* context, std::size_t chunk);

  const int helpers_;
  // The job being run. `next_` holds the job's number in its high 24 bits (so a helper that
  // read an older job can never claim a chunk of a newer one) and the range of unclaimed chunks
  // below (fork_join_team.cpp); an empty range while the leader writes the next job's fields.
  std::atomic<std::uint64_t> job_{0};
  std::atomic<std::uint64_t> next_{0};
  std::atomic<std::size_t> done_{0};
  std::atomic<Call> call_{nullptr};
  std::atomic<void*> context_{nullptr};
  std::atomic<bool> stop_{false};
  std::atomic<int> running_helpers_{0};
  std::mutex error_mutex_;
  std::exception_ptr error_;
};

// The threads a team opened now would have: what oneTBB's arena offers under the
// max_allowed_parallelism limit in force (ThreadLimit, core/parallel.h).
int team_threads();

// Opens a team on the calling thread for the scope: up to threads - 1 helpers (threads: the
// oneTBB thread limit in force, or `max_threads` if smaller and > 0). With one thread allowed,
// or inside another region, it does nothing and loops behave as without it.
class TeamRegion {
 public:
  explicit TeamRegion(int max_threads = 0);
  ~TeamRegion();
  TeamRegion(const TeamRegion&) = delete;
  TeamRegion& operator=(const TeamRegion&) = delete;

 private:
  std::unique_ptr<ForkJoinTeam> team_;
  tbb::task_group helpers_;
};

}  // namespace tide
