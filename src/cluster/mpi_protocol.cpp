// Record messages of the MPI campaign engine (mpi_protocol.h).
#include "cluster/mpi_protocol.h"

#include <cstring>
#include <stdexcept>

namespace uamc::mpi {

namespace {

struct RecordHeader {
  std::int64_t index;
  std::int32_t outcome;
  std::uint32_t reason_len;
  double failure_time;
  std::uint32_t n_params, n_metrics, n_series, reserved;
};

}  // namespace

std::vector<char> encode_record(const TrialRecord& r) {
  RecordHeader h{r.index,
                 static_cast<std::int32_t>(r.result.outcome.code),
                 static_cast<std::uint32_t>(r.result.outcome.reason.size()),
                 r.result.outcome.time,
                 static_cast<std::uint32_t>(r.params.size()),
                 static_cast<std::uint32_t>(r.result.metrics.values.size()),
                 static_cast<std::uint32_t>(r.series.size()),
                 0};
  const std::size_t nd = r.params.size() + r.result.metrics.values.size() + r.series.size();
  std::vector<char> b(sizeof h + nd * sizeof(double) + h.reason_len);
  char* p = b.data();
  std::memcpy(p, &h, sizeof h);
  p += sizeof h;
  auto put = [&](const double* d, std::size_t n) {
    if (n) std::memcpy(p, d, n * sizeof(double));
    p += n * sizeof(double);
  };
  put(r.params.data(), r.params.size());
  put(r.result.metrics.values.data(), r.result.metrics.values.size());
  put(r.series.data(), r.series.size());
  if (h.reason_len) std::memcpy(p, r.result.outcome.reason.data(), h.reason_len);
  return b;
}

void decode_record(const std::vector<char>& b, TrialRecord& r) {
  RecordHeader h{};
  if (b.size() < sizeof h) throw std::runtime_error("MPI: truncated trial record");
  std::memcpy(&h, b.data(), sizeof h);
  const std::size_t nd = std::size_t{h.n_params} + h.n_metrics + h.n_series;
  if (b.size() != sizeof h + nd * sizeof(double) + h.reason_len || h.n_metrics != r.result.metrics.values.size())
    throw std::runtime_error("MPI: malformed trial record (ranks running different uamc builds?)");
  const char* p = b.data() + sizeof h;
  r.index = h.index;
  r.result.outcome.code = static_cast<Outcome>(h.outcome);
  r.result.outcome.time = h.failure_time;
  r.result.cancelled = false;
  auto get = [&](double* d, std::size_t n) {
    if (n) std::memcpy(d, p, n * sizeof(double));
    p += n * sizeof(double);
  };
  r.params.resize(h.n_params);
  get(r.params.data(), h.n_params);
  get(r.result.metrics.values.data(), h.n_metrics);
  r.series.resize(h.n_series);
  get(r.series.data(), h.n_series);
  r.result.outcome.reason.assign(p, h.reason_len);
}

}  // namespace uamc::mpi
