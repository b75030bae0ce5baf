#include "hybridgait/core/interrupt.h"

#include <atomic>
#include <string>
#include <utility>

namespace hybridgait {
namespace {

std::atomic<int> g_signal{0};
static_assert(std::atomic<int>::is_always_lock_free, "the signal handler stores an atomic int");

extern "C" void RecordInterrupt(int number) {
  g_signal.store(number, std::memory_order_relaxed);
}

}  // namespace

int InterruptSignal() { return g_signal.load(std::memory_order_relaxed); }

void SetInterruptSignal(int number) { g_signal.store(number, std::memory_order_relaxed); }

void ThrowIfInterrupted(const char* what) {
  const int s = InterruptSignal();
  if (s == 0) return;
  const std::string name = s == SIGINT ? "SIGINT" : s == SIGTERM ? "SIGTERM" : "signal " + std::to_string(s);
  throw Interrupted("interrupted by " + name + " before " + what + "; nothing written");
}

InterruptScope::InterruptScope(bool second_ends_process) {
  SetInterruptSignal(0);
  struct sigaction action {};
  action.sa_handler = &RecordInterrupt;
  sigemptyset(&action.sa_mask);
  // SA_RESTART: reads and writes in progress are not cut short; SA_RESETHAND: a second signal of
  // the same kind ends the process as usual, for a user who does not want to wait for a stride.
  action.sa_flags = SA_RESTART | (second_ends_process ? SA_RESETHAND : 0);
  // A signal ignored already (nohup, a background job of a script) stays ignored.
  for (auto [number, previous] :
       {std::pair{SIGINT, &previous_int_}, std::pair{SIGTERM, &previous_term_}}) {
    sigaction(number, nullptr, previous);
    if (previous->sa_handler != SIG_IGN) sigaction(number, &action, nullptr);
  }
}

InterruptScope::~InterruptScope() {
  sigaction(SIGINT, &previous_int_, nullptr);
  sigaction(SIGTERM, &previous_term_, nullptr);
}

}  // namespace hybridgait
