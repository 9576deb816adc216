#pragma once
// One step of a busy wait: a pause while the wait is young, then a yield, so that a thread
// waiting on a loaded machine gives its core to whoever needs it (the fork-join team's helpers
// and leader, and the two sides of a ThreadPair).

#include <thread>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

namespace tide {

inline void spin_relax(unsigned& spins) {
  if (++spins < 4096) {
#if defined(__x86_64__) || defined(__i386__)
    _mm_pause();
#endif
  } else {
    std::this_thread::yield();
  }
}

}  // namespace tide
