#include "campaign/interrupt.h"

#include <csignal>

namespace uamc {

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
