// The progress line of a campaign on stderr: done/total, rate, ETA, failures. On a
// terminal it redraws at most 4 times a second; otherwise (logs, Slurm) a line every 10 s.
#pragma once

#include <chrono>
#include <cstdint>

namespace uamc {

class Progress {
 public:
  Progress(std::int64_t total, std::int64_t done, bool enabled);
  void add(bool failed);  // one more trial done
  void finish();          // ends the line on a terminal

 private:
  using Clock = std::chrono::steady_clock;
  std::int64_t total_, start_done_, done_, failures_ = 0;
  bool enabled_, tty_;
  Clock::time_point t0_, last_;
};

}  // namespace uamc
