#include "campaign/interrupt.h"

#include <csignal>

namespace uamc {

// The one piece of process-wide mutable state of the program, by necessity: a POSIX signal
// handler can reach nothing but static storage. Everything below the CLI receives it as an
// explicit cancel flag (RunOptions::cancel, run_trials' `cancel`).
std::atomic<bool>& interrupt_flag() {
  static std::atomic<bool> flag{false};
  return flag;
}

extern "C" void uamc_on_signal(int) { interrupt_flag().store(true); }

void install_interrupt_handlers() {
  struct sigaction sa {};
  sa.sa_handler = uamc_on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

}  // namespace uamc
