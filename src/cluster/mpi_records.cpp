// Trial records on the wire of the MPI campaign engine (mpi_records.h).
#include "cluster/mpi_records.h"

#include <cstring>
#include <stdexcept>
#include <utility>

namespace uamc::mpi {

namespace {

struct RecordHeader {
  std::int64_t index;
  std::int32_t outcome;
  std::uint32_t reason_len;
  double failure_time;
  std::uint32_t n_params, n_metrics, n_series, reserved;
};

std::size_t body_size(const RecordHeader& h) {
  return (std::size_t{h.n_params} + h.n_metrics + h.n_series) * sizeof(double) + h.reason_len;
}

}  // namespace

void append_record(std::vector<char>& out, const TrialRecord& r) {
  const RecordHeader h{r.index,
                       static_cast<std::int32_t>(r.result.outcome.code),
                       static_cast<std::uint32_t>(r.result.outcome.reason.size()),
                       r.result.outcome.time,
                       static_cast<std::uint32_t>(r.params.size()),
                       static_cast<std::uint32_t>(r.result.metrics.values.size()),
                       static_cast<std::uint32_t>(r.series.size()),
                       0};
  std::size_t at = out.size();
  out.resize(at + sizeof h + body_size(h));
  auto put = [&](const void* d, std::size_t n) {
    if (n) std::memcpy(out.data() + at, d, n);
    at += n;
  };
  put(&h, sizeof h);
  put(r.params.data(), r.params.size() * sizeof(double));
  put(r.result.metrics.values.data(), r.result.metrics.values.size() * sizeof(double));
  put(r.series.data(), r.series.size() * sizeof(double));
  put(r.result.outcome.reason.data(), h.reason_len);
}

void decode_batch(const std::vector<char>& b, const std::function<void(TrialRecord&&)>& take) {
  // Check the whole message first, so that a malformed one hands on no record.
  constexpr auto kMetrics = static_cast<std::uint32_t>(kNumMetrics);
  std::size_t n = 0;
  for (std::size_t at = 0; at < b.size(); ++n) {
    RecordHeader h{};
    if (b.size() - at < sizeof h) throw std::runtime_error("MPI: truncated trial record");
    std::memcpy(&h, b.data() + at, sizeof h);
    if (h.n_metrics != kMetrics || b.size() - at - sizeof h < body_size(h))
      throw std::runtime_error("MPI: malformed trial record (ranks running different uamc builds?)");
    at += sizeof h + body_size(h);
  }
  if (n == 0) throw std::runtime_error("MPI: empty record message");
  for (std::size_t at = 0; at < b.size();) {
    RecordHeader h{};
    std::memcpy(&h, b.data() + at, sizeof h);
    at += sizeof h;
    auto get = [&](void* d, std::size_t bytes) {
      if (bytes) std::memcpy(d, b.data() + at, bytes);
      at += bytes;
    };
    TrialRecord r;
    r.index = h.index;
    r.result.outcome.code = static_cast<Outcome>(h.outcome);
    r.result.outcome.time = h.failure_time;
    r.result.cancelled = false;
    r.params.resize(h.n_params);
    get(r.params.data(), h.n_params * sizeof(double));
    get(r.result.metrics.values.data(), h.n_metrics * sizeof(double));
    r.series.resize(h.n_series);
    get(r.series.data(), h.n_series * sizeof(double));
    r.result.outcome.reason.assign(b.data() + at, h.reason_len);
    at += h.reason_len;
    take(std::move(r));
  }
}

void RecordBatcher::add(const std::vector<char>& record, double now) {
  if (count_ == 0) oldest_ = now;
  bytes_.insert(bytes_.end(), record.begin(), record.end());
  ++count_;
}

bool RecordBatcher::due(double now) const {
  return count_ > 0 && (count_ >= max_records_ || bytes_.size() >= max_bytes_ || now - oldest_ >= max_age_s_);
}

std::vector<char> RecordBatcher::take() {
  std::vector<char> out;
  out.swap(bytes_);
  count_ = 0;
  return out;
}

}  // namespace uamc::mpi
