#pragma once
// `threads: 0` ("all cores") for `tide run`, as a measured choice between all cores and one.
//
// Two threads are not always faster: on a machine where another process holds a core, the
// team's helper (core/fork_join_team.h) and the PCG's second half (core/thread_pair.h) wait for
// a thread that the scheduler has put behind that process, at every handshake. Measured on the
// 2-core VM with a busy loop on one core (2026-12-24): the dam break took 4.58 ms a substep on
// two threads against 2.42 on one, and a new user's channel_cylinder run saw its pressure solve
// go from 1.8 to 50 ms a frame.
//
// So now and then a probe runs frames on the other thread count: the first pays for the change
// (oneTBB's workers leaving or joining, cold caches) and is not judged; if the next took less
// than kSwitchBelow of the mean time per substep of the last kRecentFrames frames on the current
// count, and the one after does as well, the run continues on that count. The first probe
// starts at frame kFirstProbe; after a switch the next comes `probe_every` frames later, after
// a probe that lost twice as long as the last wait (the first wait half a period), up to
// kMaxBackoff periods. Only all cores and one thread are tried: on a large machine with one
// busy core, all but one would do better than either, and is not tried.
//
// Results do not depend on the thread count (bitwise; the scene test Determinism), so only the
// wall time changes. A run that fixes `threads` (or --threads) is never changed. On an idle
// machine the probes cost two frames at one thread's speed now and then: about 1% (measured,
// README "On a busy machine").

#include <cstddef>
#include <deque>

namespace tide {

class ThreadChoice {
 public:
  static constexpr int kDefaultProbeEvery = 60;
  static constexpr double kSwitchBelow = 0.85;  // a probe must be 15% faster: frames are noisy
  static constexpr std::size_t kRecentFrames = 5;
  static constexpr int kFirstProbe = 11;         // frames 1-5 (start-up) are out of the window
  static constexpr int kMaxBackoff = 4;

  // configured: the scene's `threads` (0: choose); cores: what all cores means here.
  ThreadChoice(int configured, int cores, int probe_every = kDefaultProbeEvery);

  // The thread limit for the next frame: 1, or 0 for none (all cores; with a fixed `threads`,
  // always 0: the run's own limit applies).
  int next_frame();
  // What that frame cost.
  void record(double wall_ms, int substeps);

  bool adaptive() const { return adaptive_; }
  int frames_on_one_thread() const { return frames_on_one_; }
  int switches() const { return switches_; }

 private:
  bool adaptive_;
  int cores_, probe_every_;
  int current_;          // the count the run is on (cores_ or 1) when adaptive
  int frame_ = 0;        // frames chosen so far
  // Where the probe is: its unjudged first frame, its first judged frame, the confirming one.
  enum class Stage { kNone, kWarmUp, kFirst, kSecond };
  Stage stage_ = Stage::kNone;
  int interval_;    // frames from the end of the last probe to the start of the next
  int next_probe_;
  std::deque<double> recent_;  // ms per substep of the last frames on current_
  int frames_on_one_ = 0, switches_ = 0;
};

}  // namespace tide
