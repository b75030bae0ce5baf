// Interrupts (SIGINT, SIGTERM) as a request to stop: the handler only records the signal, and the
// work checks the request between strides (the simulator ends its run with status "interrupted",
// so every search, scan and continuation above it ends within a stride) and before a result file
// is written (none is: hybridgait::Interrupted is thrown instead). The command line and the Python
// module then report the interrupt (exit 128 + signal; KeyboardInterrupt) with every temporary
// file removed and every child process (ffmpeg) waited for.
#pragma once

#include <csignal>

#include "hybridgait/core/errors.h"

namespace hybridgait {

// Thrown where a result would be written after an interrupt was requested.
class Interrupted : public Error {
 public:
  using Error::Error;
};

// The signal whose interrupt is pending (SIGINT, SIGTERM), or 0. Safe from any thread.
int InterruptSignal();
inline bool InterruptRequested() { return InterruptSignal() != 0; }
// Records an interrupt as the handler does (tests), or clears it (signal 0).
void SetInterruptSignal(int number);
// Throws Interrupted ("interrupted by SIGINT before WHAT") if an interrupt is pending.
void ThrowIfInterrupted(const char* what);

// While it lives: SIGINT and SIGTERM record an interrupt instead of ending the process (with
// second_ends_process, a second one of the same kind ends it as the default action does; a signal
// that was ignored stays ignored); the previous handlers come back when it goes. Clears any
// earlier pending interrupt when made. Not to be nested across threads.
class InterruptScope {
 public:
  explicit InterruptScope(bool second_ends_process);
  ~InterruptScope();
  InterruptScope(const InterruptScope&) = delete;
  InterruptScope& operator=(const InterruptScope&) = delete;

 private:
  struct sigaction previous_int_ {}, previous_term_ {};
};

}  // namespace hybridgait
