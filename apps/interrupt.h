#pragma once
// Ctrl-C for `tide run`: while an InterruptHandler is alive, SIGINT and SIGTERM do not kill the
// process; they set a flag that the frame loop reads after each frame, so the run finishes the
// frame, writes it and a checkpoint, and exits with status 130 (apps/run_scene.cpp). The handler
// does only async-signal-safe things: lock-free atomics, clock_gettime, getppid, write(2) of one
// fixed line, and for a second request sigaction and raise. A second request takes the default action
// and stops the process at once (files are written whole, so nothing is left half-written): a
// second Ctrl-C from the terminal, or a signal from another process. The same signal again
// within a second, from the process that sent the first or from tide's parent, is one request
// sent twice, and is ignored: GNU timeout signals the child and then its process group, so
// `timeout -s INT 60 tide run ...` delivers its signal twice within microseconds (it cost the
// checkpoint about one run in fifteen), and it forwards a terminal's Ctrl-C that tide has
// already had from the terminal.

#include <csignal>

namespace tide {

class InterruptHandler {
 public:
  InterruptHandler();   // installs the handlers and clears the flag
  ~InterruptHandler();  // restores the previous handlers
  InterruptHandler(const InterruptHandler&) = delete;
  InterruptHandler& operator=(const InterruptHandler&) = delete;

  // The signal that asked to stop (SIGINT or SIGTERM), or 0.
  static int requested();

 private:
  struct sigaction previous_int_{};
  struct sigaction previous_term_{};
};

}  // namespace tide
