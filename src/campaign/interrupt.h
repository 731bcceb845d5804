// SIGINT/SIGTERM as a flag: the command line installs the handlers and passes the flag to
// the engines as their cancel flag (RunOptions::cancel, MergeOptions::cancel); the engines
// themselves install no handler. A signal abandons the trials in flight; the file is then
// closed cleanly and the command exits 130 with the resume command.
#pragma once

#include <atomic>

namespace uamc {

/// The process's interrupt flag (set by the handlers below; tests may set it too).
std::atomic<bool>& interrupt_flag();
/// Installs SIGINT/SIGTERM handlers that set interrupt_flag() (idempotent).
void install_interrupt_handlers();

}  // namespace uamc
