#include "apps/interrupt.h"

#include <time.h>
#include <unistd.h>

#include <atomic>
#include <cstdint>

namespace tide {
namespace {

// The first request, set once by the handler, read by the frame loop: kSet | signal << 32 |
// sending pid (0 from the terminal). One 64-bit word, so that a repeat handled at the same
// moment on another thread (with worker threads the signal may be handled on any of them) sees
// a complete first request. A lock-free atomic rather than a volatile sig_atomic_t.
constexpr std::uint64_t kSet = std::uint64_t{1} << 40;
std::atomic<std::uint64_t> g_first{0};
std::atomic<std::int64_t> g_first_ns{0};  // CLOCK_MONOTONIC of the first; 0 while being stored
static_assert(std::atomic<std::uint64_t>::is_always_lock_free, "the flag must be async-signal-safe");
static_assert(std::atomic<std::int64_t>::is_always_lock_free, "the flag must be async-signal-safe");

// A repeat within this of the first request may be that request sent twice (on_interrupt).
constexpr std::int64_t kRepeatWindowNs = 1'000'000'000;

std::int64_t monotonic_ns() {  // clock_gettime is async-signal-safe (POSIX.1-2008)
  timespec t{};
  ::clock_gettime(CLOCK_MONOTONIC, &t);
  return static_cast<std::int64_t>(t.tv_sec) * 1'000'000'000 + t.tv_nsec;
}

void say(const char* line, std::size_t length) {
  // The result is deliberately ignored: nothing safe could be done about a failed write here.
  [[maybe_unused]] const ssize_t n = ::write(STDERR_FILENO, line, length);
}

extern "C" void on_interrupt(int signal, siginfo_t* info, void*) {
  // Only a process names itself as sender (kill(2), sigqueue(3)); the terminal's Ctrl-C comes
  // from the kernel, sender 0, so a second Ctrl-C always counts.
  const bool from_process = info && (info->si_code == SI_USER || info->si_code == SI_QUEUE);
  const std::uint32_t sender = from_process ? static_cast<std::uint32_t>(info->si_pid) : 0;
  std::uint64_t expected = 0;
  const std::uint64_t first = kSet | static_cast<std::uint64_t>(signal) << 32 | sender;
  if (g_first.compare_exchange_strong(expected, first)) {
    g_first_ns.store(monotonic_ns());
    static const char kLine[] =
        "\ntide: interrupted: finishing the current frame, then writing a checkpoint "
        "(again to stop at once)\n";
    say(kLine, sizeof(kLine) - 1);
    return;
  }
  // A repeat of the same signal within the window is the same request when it comes from the
  // process that sent the first, or from tide's parent: GNU timeout signals the child and then
  // its whole process group (the same process twice within microseconds), and forwards a
  // terminal's Ctrl-C, which tide has already received from the terminal itself. Anything else
  // (a second Ctrl-C, another signal, another process) asks to stop at once.
  const std::int64_t since = g_first_ns.load();
  const bool same_signal = ((expected >> 32) & 0xff) == static_cast<std::uint64_t>(signal);
  const std::uint32_t first_sender = static_cast<std::uint32_t>(expected & 0xffffffffu);
  const bool same_sender =
      sender != 0 && (sender == first_sender || sender == static_cast<std::uint32_t>(::getppid()));
  const bool same_request =
      same_signal && same_sender && (since == 0 || monotonic_ns() - since < kRepeatWindowNs);
  if (same_request) return;
  struct sigaction fallback {};
  fallback.sa_handler = SIG_DFL;
  sigemptyset(&fallback.sa_mask);
  ::sigaction(signal, &fallback, nullptr);
  ::raise(signal);  // delivered, with the default action, once this handler returns
}

}  // namespace

InterruptHandler::InterruptHandler() {
  g_first.store(0);
  g_first_ns.store(0);
  struct sigaction action {};
  action.sa_sigaction = on_interrupt;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_SIGINFO | SA_RESTART;
  sigaction(SIGINT, &action, &previous_int_);
  sigaction(SIGTERM, &action, &previous_term_);
}

InterruptHandler::~InterruptHandler() {
  sigaction(SIGINT, &previous_int_, nullptr);
  sigaction(SIGTERM, &previous_term_, nullptr);
}

int InterruptHandler::requested() {
  const std::uint64_t first = g_first.load(std::memory_order_relaxed);
  return first == 0 ? 0 : static_cast<int>((first >> 32) & 0xff);
}

}  // namespace tide
