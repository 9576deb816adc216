#include "core/fork_join_team.h"

#include <algorithm>

#include <tbb/global_control.h>
#include <tbb/task_arena.h>

#include "core/spin_wait.h"

namespace tide {
namespace {

thread_local ForkJoinTeam* t_led_team = nullptr;
thread_local bool t_in_chunk = false;

// `next_` packs the job's tag (24 bits), the first unclaimed chunk `lo` and one past the last
// unclaimed chunk `hi` (20 bits each); lo == hi once every chunk is claimed, and the kClosed
// pattern while the leader writes the next job's fields.
constexpr std::uint64_t kChunkBits = 20;
constexpr std::uint64_t kChunkMask = (std::uint64_t{1} << kChunkBits) - 1;
constexpr std::uint64_t kTagMask = (std::uint64_t{1} << 24) - 1;
constexpr std::uint64_t kClosed = kChunkMask;  // lo = hi = all ones: nothing to claim

std::uint64_t job_tag(std::uint64_t job) { return job & kTagMask; }
std::uint64_t job_of(std::uint64_t next) { return next >> (2 * kChunkBits); }
std::uint64_t lo_of(std::uint64_t next) { return (next >> kChunkBits) & kChunkMask; }
std::uint64_t hi_of(std::uint64_t next) { return next & kChunkMask; }
std::uint64_t pack(std::uint64_t tag, std::uint64_t lo, std::uint64_t hi) {
  return tag << (2 * kChunkBits) | lo << kChunkBits | hi;
}

}  // namespace

ForkJoinTeam* ForkJoinTeam::current() { return t_in_chunk ? nullptr : t_led_team; }

bool ForkJoinTeam::inside_chunk() { return t_in_chunk; }

void ForkJoinTeam::run_chunk(Call call, void* context, std::size_t chunk) {
  const bool outer = t_in_chunk;
  t_in_chunk = true;
  try {
    call(context, chunk);
  } catch (...) {
    std::lock_guard<std::mutex> lock(error_mutex_);
    if (!error_) error_ = std::current_exception();
  }
  t_in_chunk = outer;
}

bool ForkJoinTeam::claim_and_run(std::uint64_t job, bool from_back) {
  std::uint64_t next = next_.load();
  for (;;) {
    if (job_of(next) != job_tag(job)) return false;
    const std::uint64_t lo = lo_of(next), hi = hi_of(next);
    if (lo >= hi) return false;  // all claimed (or closed: lo = hi)
    // Read after `next`: if these are already the following job's, the leader closed `next_`
    // before writing them, and the exchange below fails.
    const Call call = call_.load();
    void* const context = context_.load();
    const std::uint64_t chunk = from_back ? hi - 1 : lo;
    const std::uint64_t claimed =
        from_back ? pack(job_tag(job), lo, hi - 1) : pack(job_tag(job), lo + 1, hi);
    if (next_.compare_exchange_weak(next, claimed)) {
      run_chunk(call, context, static_cast<std::size_t>(chunk));
      done_.fetch_add(1);
      return true;
    }
  }
}

void ForkJoinTeam::run_job(std::size_t chunks, Call call, void* context) {
  if (chunks == 0) return;
  if (chunks > kChunkMask - 1) {
    // More chunks than `next_` can count: rounds of at most kChunkMask - 1, one after another.
    struct Round {
      Call call;
      void* context;
      std::size_t base;
    };
    for (std::size_t base = 0; base < chunks; base += kChunkMask - 1) {
      Round round{call, context, base};
      run_job(std::min<std::size_t>(chunks - base, kChunkMask - 1),
              [](void* r, std::size_t chunk) {
                const Round& round = *static_cast<const Round*>(r);
                round.call(round.context, round.base + chunk);
              },
              &round);
    }
    return;
  }
  if (chunks > 1) {
    // Every chunk of the previous job has finished (the leader waited for it), so no helper
    // can be inside one; helpers still trying to claim one fail on the job number.
    const std::uint64_t job = job_.load() + 1;
    next_.store(pack(job_tag(job), kClosed, kClosed));
    call_.store(call);
    context_.store(context);
    done_.store(0);
    next_.store(pack(job_tag(job), 0, chunks));
    job_.store(job);
    // The leader claims from the front, helpers from the back: each thread keeps working on
    // the same end of the index range from loop to loop, so the data it last wrote is still in
    // its own cache (chunks claimed in one order moved between the cores from loop to loop).
    while (claim_and_run(job, false)) {
    }
    unsigned spins = 0;
    while (done_.load() != chunks) spin_relax(spins);
  } else {
    run_chunk(call, context, 0);
  }
  if (error_) {
    std::exception_ptr error;
    std::swap(error, error_);
    std::rethrow_exception(error);
  }
}

void ForkJoinTeam::help() {
  running_helpers_.fetch_add(1);
  std::uint64_t seen = 0;
  unsigned spins = 0;
  while (!stop_.load()) {
    const std::uint64_t job = job_.load();
    if (job != seen) {
      seen = job;
      while (claim_and_run(job, true)) {
      }
      spins = 0;
    } else {
      spin_relax(spins);
    }
  }
  running_helpers_.fetch_sub(1);
}

int team_threads() {
  return static_cast<int>(std::min<std::size_t>(
      tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism),
      static_cast<std::size_t>(tbb::this_task_arena::max_concurrency())));
}

TeamRegion::TeamRegion(int max_threads) {
  if (t_led_team != nullptr || t_in_chunk) return;  // nested: the outer region serves
  int threads = team_threads();
  if (max_threads > 0) threads = std::min(threads, max_threads);
  if (threads <= 1) return;
  team_.reset(new ForkJoinTeam(threads - 1));
  ForkJoinTeam* team = team_.get();
  for (int h = 0; h < threads - 1; ++h) helpers_.run([team] { team->help(); });
  t_led_team = team;
}

TeamRegion::~TeamRegion() {
  if (!team_) return;
  t_led_team = nullptr;
  team_->stop_.store(true);
  helpers_.wait();
}

}  // namespace tide
