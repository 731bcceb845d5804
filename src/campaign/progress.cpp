#include "campaign/progress.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>

namespace uamc {

Progress::Progress(std::int64_t total, std::int64_t done, bool enabled)
    : total_(total), start_done_(done), done_(done), enabled_(enabled), tty_(isatty(STDERR_FILENO)), t0_(Clock::now()), last_(t0_) {}

void Progress::add(bool failed) {
  ++done_;
  failures_ += failed;
  const auto now = Clock::now();
  const double since = std::chrono::duration<double>(now - last_).count();
  if (!enabled_ || (since < (tty_ ? 0.25 : 10.0) && done_ != total_)) return;
  last_ = now;
  const double el = std::chrono::duration<double>(now - t0_).count();
  const double rate = (done_ - start_done_) / std::max(el, 1e-9);
  const double eta = rate > 0 ? (total_ - done_) / rate : 0;
  std::fprintf(stderr, "%s%lld/%lld trials  %.2f trials/s  ETA %.0f s  failures %lld%s", tty_ ? "\r" : "",
               static_cast<long long>(done_), static_cast<long long>(total_), rate, eta, static_cast<long long>(failures_),
               tty_ ? "   " : "\n");
  if (tty_ && done_ == total_) std::fputc('\n', stderr);
  std::fflush(stderr);
}

void Progress::finish() {
  if (enabled_ && tty_ && done_ != total_) std::fputc('\n', stderr);
}

}  // namespace uamc
