// The MPI engine's record messages (cluster/mpi_records.h): a batch of records decodes to
// the same records bit for bit (NaN payloads, signed zeros, reasons, series), a damaged
// message hands on nothing, and the batcher's bounds. Whether batching changes any bit of a
// result file is checked end to end by tests/campaign/test_mpi.sh (MPI build).
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <vector>

#include "cluster/mpi_records.h"

using namespace uamc;
using namespace uamc::mpi;

namespace {

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }
bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (!same_bits(a[i], b[i])) return false;
  return true;
}

TrialRecord record(std::int64_t index, std::size_t n_series, const std::string& reason) {
  TrialRecord r;
  r.index = index;
  r.result.outcome.code = reason.empty() ? Outcome::kSuccess : Outcome::kTiltLimit;
  r.result.outcome.time = 0.1 * static_cast<double>(index) + 1e-17;
  r.result.outcome.reason = reason;
  for (int k = 0; k < 18; ++k) r.params.push_back(std::ldexp(1.0 + k, -k) / 3.0);
  r.params[3] = -0.0;
  double payload_nan;
  const std::uint64_t bits = 0x7ff8dead0000beefULL;  // a NaN with a payload
  std::memcpy(&payload_nan, &bits, sizeof bits);
  for (std::size_t k = 0; k < r.result.metrics.values.size(); ++k) r.result.metrics.values[k] = std::sqrt(2.0 + k);
  r.result.metrics.values[0] = payload_nan;
  r.result.metrics.values[1] = std::numeric_limits<double>::infinity();
  r.result.metrics.values[2] = std::numeric_limits<double>::denorm_min();
  for (std::size_t k = 0; k < n_series; ++k) r.series.push_back(std::sin(static_cast<double>(k)));
  return r;
}

}  // namespace

TEST_CASE("a batch of trial records decodes to the same records, bit for bit and in order", "[mpi]") {
  std::vector<TrialRecord> in;
  in.push_back(record(0, 0, ""));
  in.push_back(record(41, 201 * 15, "tilt 1.31 rad > limit 1.3 rad at t = 4.2 s"));  // with its time series
  in.push_back(record(7, 0, "x"));
  std::vector<char> msg;
  for (const auto& r : in) append_record(msg, r);
  std::vector<TrialRecord> out;
  decode_batch(msg, [&](TrialRecord&& r) { out.push_back(std::move(r)); });
  REQUIRE(out.size() == in.size());
  for (std::size_t i = 0; i < in.size(); ++i) {
    CHECK(out[i].index == in[i].index);
    CHECK(out[i].result.outcome.code == in[i].result.outcome.code);
    CHECK(same_bits(out[i].result.outcome.time, in[i].result.outcome.time));
    CHECK(out[i].result.outcome.reason == in[i].result.outcome.reason);
    CHECK(same_bits(out[i].params, in[i].params));
    CHECK(same_bits(std::vector<double>(out[i].result.metrics.values.begin(), out[i].result.metrics.values.end()),
                    std::vector<double>(in[i].result.metrics.values.begin(), in[i].result.metrics.values.end())));
    CHECK(same_bits(out[i].series, in[i].series));
    CHECK_FALSE(out[i].result.cancelled);
  }
  // The first record of the batch is that record's message alone: a batch is records end to end.
  std::vector<char> one;
  append_record(one, in[0]);
  CHECK(std::vector<char>(msg.begin(), msg.begin() + static_cast<std::ptrdiff_t>(one.size())) == one);
}

TEST_CASE("a truncated, extended or empty record message is refused before any record is handed on", "[mpi]") {
  std::vector<char> msg;
  append_record(msg, record(1, 0, ""));
  append_record(msg, record(2, 30, "r"));
  int handed = 0;
  const auto count = [&](TrialRecord&&) { ++handed; };
  for (const std::size_t cut : {msg.size() - 1, msg.size() - 8 * 30 - 1, std::size_t{10}}) {
    std::vector<char> bad(msg.begin(), msg.begin() + static_cast<std::ptrdiff_t>(cut));
    CHECK_THROWS_AS(decode_batch(bad, count), std::runtime_error);
  }
  std::vector<char> longer = msg;
  longer.push_back('\0');
  CHECK_THROWS_AS(decode_batch(longer, count), std::runtime_error);
  CHECK_THROWS_AS(decode_batch({}, count), std::runtime_error);
  CHECK(handed == 0);
  decode_batch(msg, count);
  CHECK(handed == 2);
}

TEST_CASE("the record batcher is due at its record count, its byte size or its age, whichever comes first", "[mpi]") {
  std::vector<char> r;
  append_record(r, record(3, 0, ""));
  RecordBatcher by_count(3, 1 << 20, 10.0);
  CHECK_FALSE(by_count.due(0.0));  // empty: never due
  by_count.add(r, 0.0);
  by_count.add(r, 0.1);
  CHECK_FALSE(by_count.due(0.2));
  by_count.add(r, 0.2);
  CHECK(by_count.due(0.2));
  const std::vector<char> taken = by_count.take();
  CHECK(taken.size() == 3 * r.size());
  CHECK(by_count.empty());
  CHECK_FALSE(by_count.due(100.0));

  RecordBatcher by_bytes(1000, 2 * r.size(), 10.0);
  by_bytes.add(r, 0.0);
  CHECK_FALSE(by_bytes.due(0.0));
  by_bytes.add(r, 0.0);
  CHECK(by_bytes.due(0.0));

  RecordBatcher by_age(1000, 1 << 20, 1.0);
  by_age.add(r, 5.0);
  by_age.add(r, 5.9);
  CHECK_FALSE(by_age.due(5.99));
  CHECK(by_age.due(6.0));  // the oldest record's age counts
}
