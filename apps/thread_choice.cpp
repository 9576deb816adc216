#include "apps/thread_choice.h"

#include <algorithm>
#include <numeric>

namespace tide {

ThreadChoice::ThreadChoice(int configured, int cores, int probe_every)
    : adaptive_(configured == 0 && cores > 1),
      cores_(std::max(cores, 1)),
      probe_every_(std::max(probe_every, 2)),
      current_(cores_) {}

int ThreadChoice::next_frame() {
  if (!adaptive_) return 0;  // the run's own limit applies
  ++frame_;
  // The first probe once the start-up frames are out of the window (the first frames pay for
  // first allocations and a cold cache), then one a period; a probe that came out faster is
  // repeated on the next frame before the run switches.
  probing_ = confirming_ || (frame_ > kFirstProbe - 1 && (frame_ - kFirstProbe) % probe_every_ == 0);
  const int threads = probing_ ? (current_ == 1 ? cores_ : 1) : current_;
  if (threads == 1) ++frames_on_one_;
  return threads == cores_ ? 0 : threads;
}

void ThreadChoice::record(double wall_ms, int substeps) {
  if (!adaptive_ || substeps <= 0) return;
  const double per_substep = wall_ms / substeps;
  if (!probing_) {
    recent_.push_back(per_substep);
    if (recent_.size() > kRecentFrames) recent_.pop_front();
    return;
  }
  const double mean =
      std::accumulate(recent_.begin(), recent_.end(), 0.0) / static_cast<double>(recent_.size());
  const bool faster = per_substep < kSwitchBelow * mean;
  if (faster && confirming_) {
    current_ = current_ == 1 ? cores_ : 1;
    recent_.assign(1, per_substep);
    ++switches_;
  }
  confirming_ = faster && !confirming_;
}

}  // namespace tide
