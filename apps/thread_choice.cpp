#include "apps/thread_choice.h"

#include <algorithm>
#include <numeric>

namespace tide {

ThreadChoice::ThreadChoice(int configured, int cores, int probe_every)
    : adaptive_(configured == 0 && cores > 1),
      cores_(std::max(cores, 1)),
      probe_every_(std::max(probe_every, 2)),
      current_(cores_),
      interval_(probe_every_ / 2),
      next_probe_(kFirstProbe) {}

int ThreadChoice::next_frame() {
  if (!adaptive_) return 0;  // the run's own limit applies
  ++frame_;
  // The first probe once the start-up frames are out of the window (the first frames pay for
  // first allocations and a cold cache), the next as record() schedules it.
  if (stage_ == Stage::kNone && frame_ == next_probe_) stage_ = Stage::kWarmUp;
  const int threads = stage_ != Stage::kNone ? (current_ == 1 ? cores_ : 1) : current_;
  if (threads == 1) ++frames_on_one_;
  return threads == cores_ ? 0 : threads;
}

void ThreadChoice::record(double wall_ms, int substeps) {
  if (!adaptive_ || substeps <= 0) return;
  const double per_substep = wall_ms / substeps;
  switch (stage_) {
    case Stage::kNone:
      recent_.push_back(per_substep);
      if (recent_.size() > kRecentFrames) recent_.pop_front();
      return;
    case Stage::kWarmUp:  // the other count's first frame pays for the change: not judged
      stage_ = Stage::kFirst;
      return;
    case Stage::kFirst:
    case Stage::kSecond:
      break;
  }
  const double mean =
      std::accumulate(recent_.begin(), recent_.end(), 0.0) / static_cast<double>(recent_.size());
  const bool faster = per_substep < kSwitchBelow * mean;
  if (faster && stage_ == Stage::kFirst) {
    stage_ = Stage::kSecond;  // the next frame must confirm it
    return;
  }
  if (faster) {
    current_ = current_ == 1 ? cores_ : 1;
    recent_.assign(1, per_substep);
    ++switches_;
  }
  stage_ = Stage::kNone;
  // After a switch the next probe comes a period later; after a probe that lost, twice as long
  // as the last wait (up to kMaxBackoff periods): on a busy machine a frame on all cores can cost
  // many ordinary ones, and on an idle one the probes cost less and less.
  interval_ = faster ? probe_every_ : std::min(2 * interval_, kMaxBackoff * probe_every_);
  next_probe_ = frame_ + interval_;
}

}  // namespace tide
