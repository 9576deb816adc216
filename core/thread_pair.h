#pragma once
// Handshakes between the two threads of one piece of work that both run from start to end
// (the two halves of a PCG solve, solvers/pcg.h), for when a fork-join per step costs too much.
//
// Each thread holds a ThreadPair::Side. signal() tells the other thread that everything written
// before it is ready; wait() returns once the other thread has signalled as many times as this
// one has waited (so the n-th wait matches the other's n-th signal, and the writes before that
// signal are visible after it). barrier() is a signal and a wait. A handshake moves one cache
// line each way (the two counters sit on lines of their own), against the several lines of a
// fork-join (claiming chunks, counting them done), which on the 2-core VM cost ~520 ns each
// (README, Method, "Parallelism").
//
// Both threads must be running: a wait spins until the other signals. Run the sides only as
// the two chunks of one team job whose helper is known to be running
// (ForkJoinTeam::helpers_running), never where one thread could end up running both.

#include <atomic>
#include <cstdint>

#include "core/spin_wait.h"

namespace tide {

class ThreadPair {
 public:
  class Side {
   public:
    Side(ThreadPair& pair, int self)
        : own_(pair.count_[self].value), other_(pair.count_[1 - self].value) {}
    void signal() { own_.store(++sent_, std::memory_order_release); }
    void wait() {
      ++awaited_;
      unsigned spins = 0;
      while (other_.load(std::memory_order_acquire) < awaited_) spin_relax(spins);
    }
    void barrier() {
      signal();
      wait();
    }

   private:
    std::atomic<std::uint64_t>& own_;
    const std::atomic<std::uint64_t>& other_;
    std::uint64_t sent_ = 0, awaited_ = 0;
  };

 private:
  struct alignas(64) Counter {
    std::atomic<std::uint64_t> value{0};
  };
  Counter count_[2];
};

}  // namespace tide
