#include <hdf5.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <numeric>
#include <random>

#include "storage/h5file.h"
#include "storage/row_array.h"
#include "storage/trial_table.h"
#include "storage_test_util.h"

using namespace uamc::storage;
using uamc::storage::test::same_bits;
using uamc::storage::test::temp_file;

namespace {

const std::vector<std::string> kOutcomes = {"success",           "non_finite_state", "tilt_limit",
                                            "position_error_limit", "singular_attitude", "singular_thrust",
                                            "a_hat_at_bound",    "controller_non_finite", "not_run"};
constexpr std::int32_t kNotRun = 8;

TrialTableSpec spec(std::int64_t n) {
  TrialTableSpec s;
  s.n_rows = n;
  // Deliberately not in alphabetical order: order of creation must survive a reopen.
  s.params = {{"vehicle.mass", {"kg", "UAV mass"}}, {"disturbance.force_w[0]", {"N", "force x"}},
              {"arm.link1_mass", {"kg", "link 1 mass"}}};
  s.metrics = {{"rms_pos_err", {"m", "RMS position error"}}, {"max_tilt", {"rad", "max tilt"}},
               {"effort_thrust", {"N^2 s", "thrust effort"}}};
  s.outcome_names = kOutcomes;
  s.not_run_outcome = kNotRun;
  return s;
}

TrialRow expected_row(std::int64_t i) {
  TrialRow r;
  r.index = i;
  r.outcome = static_cast<std::int32_t>(i % 8);
  r.failure_time = 0.01 * static_cast<double>(i);
  const double x = static_cast<double>(i);
  r.params = {1.5 + 1e-3 * x, std::sin(x), -x};
  r.metrics = {std::sqrt(x + 0.5), std::cos(x) * 1e-12, x * x};
  if (i % 97 == 5) r.metrics[1] = std::numeric_limits<double>::quiet_NaN();  // NaN metrics are data too
  return r;
}

bool same_row(const TrialRow& a, const TrialRow& b) {
  if (a.index != b.index || a.outcome != b.outcome || !same_bits(a.failure_time, b.failure_time)) return false;
  if (a.params.size() != b.params.size() || a.metrics.size() != b.metrics.size()) return false;
  for (std::size_t c = 0; c < a.params.size(); ++c)
    if (!same_bits(a.params[c], b.params[c])) return false;
  for (std::size_t c = 0; c < a.metrics.size(); ++c)
    if (!same_bits(a.metrics[c], b.metrics[c])) return false;
  return true;
}

std::vector<TrialRow> rows_of(const std::vector<std::int64_t>& indices) {
  std::vector<TrialRow> out;
  for (auto i : indices) out.push_back(expected_row(i));
  return out;
}

// Checks that written rows hold their values and every other row is pristine.
void check_table(const TrialTable& t, const std::vector<bool>& written) {
  const auto status = t.status();
  REQUIRE(status.size() == written.size());
  const auto outcome = t.read_outcome();
  const auto ft = t.read_failure_time();
  const auto mass = t.read_param("vehicle.mass");
  const auto rms = t.read_metric("rms_pos_err");
  for (std::size_t i = 0; i < written.size(); ++i) {
    INFO("row " << i);
    const auto e = expected_row(static_cast<std::int64_t>(i));
    if (written[i]) {
      REQUIRE(status[i] == 1);
      REQUIRE(outcome[i] == e.outcome);
      REQUIRE(same_bits(ft[i], e.failure_time));
      REQUIRE(same_bits(mass[i], e.params[0]));
      REQUIRE(same_bits(rms[i], e.metrics[0]));
    } else {
      REQUIRE(status[i] == 0);
      REQUIRE(outcome[i] == kNotRun);
      REQUIRE(std::isnan(ft[i]));
      REQUIRE(std::isnan(mass[i]));
      REQUIRE(std::isnan(rms[i]));
    }
  }
  for (std::size_t i = 0; i < written.size(); i += 37)
    if (written[i]) REQUIRE(same_row(t.read_row(static_cast<std::int64_t>(i)), expected_row(static_cast<std::int64_t>(i))));
}

}  // namespace

TEST_CASE("Trial rows written out of order read back exactly and unwritten rows stay not run", "[storage][trials]") {
  const std::string path = temp_file("trials_out_of_order");
  H5File f = H5File::create(path, false);
  const std::int64_t n = 20000;  // more than one chunk per column
  TrialTable t = TrialTable::create(f, "/trials", spec(n));
  std::vector<bool> written(n, false);
  std::mt19937_64 rng(42);
  // Contiguous runs in reverse order, a shuffled scattered set (point selection), and rows
  // at both ends.
  std::vector<std::vector<std::int64_t>> calls = {{}, {}, {0, n - 1}};
  for (std::int64_t i = 300; i >= 100; --i) calls[0].push_back(i);
  for (std::int64_t i = 1000; i < 19000; i += 7) calls[1].push_back(i);
  std::shuffle(calls[1].begin(), calls[1].end(), rng);
  for (const auto& c : calls) {
    t.write_rows(rows_of(c));
    for (auto i : c) written[static_cast<std::size_t>(i)] = true;
  }
  REQUIRE(t.n_done() == std::count(written.begin(), written.end(), true));
  check_table(t, written);
  std::vector<std::int64_t> idx(n);
  std::iota(idx.begin(), idx.end(), std::int64_t{0});
  REQUIRE(t.read_index() == idx);
  REQUIRE(t.outcome_names() == kOutcomes);
  REQUIRE(f.get_attr_strings("/trials/outcome", "outcome_names") == kOutcomes);
  REQUIRE(f.read_meta("/trials/metrics/rms_pos_err").unit == "m");
  REQUIRE(f.read_meta("/trials/failure_time").unit == "s");
}

TEST_CASE("A reopened trial table shows the status and the columns in creation order and accepts more rows",
          "[storage][trials]") {
  const std::string path = temp_file("trials_resume");
  std::vector<bool> written(500, false);
  {
    H5File f = H5File::create(path, false);
    TrialTable t = TrialTable::create(f, "/trials", spec(500));
    t.write_rows(rows_of({3, 1, 4, 159, 26}));
    for (int i : {3, 1, 4, 159, 26}) written[i] = true;
  }
  {
    H5File f = H5File::open_rw(path);
    TrialTable t = TrialTable::open(f, "/trials");
    REQUIRE(t.n_rows() == 500);
    REQUIRE(t.param_names() == std::vector<std::string>{"vehicle.mass", "disturbance.force_w[0]", "arm.link1_mass"});
    REQUIRE(t.metric_names() == std::vector<std::string>{"rms_pos_err", "max_tilt", "effort_thrust"});
    REQUIRE(t.not_run_outcome() == kNotRun);
    REQUIRE(t.outcome_names() == kOutcomes);
    check_table(t, written);
    std::vector<std::int64_t> rest;
    for (std::int64_t i = 0; i < 500; ++i)
      if (!written[static_cast<std::size_t>(i)]) rest.push_back(i);
    t.write_rows(rows_of(rest), Durability::power_loss);  // with fsync between the phases
    std::fill(written.begin(), written.end(), true);
  }
  H5File f = H5File::open_ro(path);
  TrialTable t = TrialTable::open(f, "/trials");
  check_table(t, written);
  REQUIRE_THROWS_AS(t.write_rows(rows_of({0})), StorageError);  // read-only file
}

TEST_CASE("write_rows rejects bad rows before writing any of them", "[storage][trials]") {
  H5File f = H5File::create(temp_file("trials_bad_rows"), false);
  TrialTable t = TrialTable::create(f, "/trials", spec(10));
  auto bad_size = rows_of({1, 2});
  bad_size[1].metrics.pop_back();
  REQUIRE_THROWS_AS(t.write_rows(bad_size), StorageError);
  REQUIRE_THROWS_AS(t.write_rows(rows_of({1, 10})), StorageError);
  REQUIRE_THROWS_AS(t.write_rows(rows_of({-1})), StorageError);
  REQUIRE_THROWS_AS(t.write_rows(rows_of({4, 5, 4})), StorageError);
  REQUIRE(t.n_done() == 0);
  REQUIRE(std::isnan(t.read_param("vehicle.mass")[1]));
  REQUIRE_THROWS_AS(TrialTable::create(f, "/trials", spec(10)), StorageError);  // exists
  auto dup = spec(3);
  dup.metrics.push_back(dup.metrics[0]);
  REQUIRE_THROWS_AS(TrialTable::create(f, "/other", dup), StorageError);
  auto slash = spec(3);
  slash.params[0].name = "a/b";
  REQUIRE_THROWS_AS(TrialTable::create(f, "/other2", slash), StorageError);
}

TEST_CASE("Writing trial rows and series rows changes no byte outside their chunks", "[storage][trials]") {
  // The crash-safety argument: once created, a table's metadata never changes.
  const std::string path = temp_file("trials_bytes");
  H5File f = H5File::create(path, false);
  TrialTable t = TrialTable::create(f, "/trials", spec(30000));
  // A campaign file also fills down-sampled series rows during the run.
  RowArray series = RowArray::create(f, "/timeseries/p", 40, {100, 3}, {"m", "position", "W", "x,y,z"});
  f.flush();
  const auto before = uamc::storage::test::file_bytes(path);
  std::vector<std::int64_t> some;
  for (std::int64_t i = 5; i < 30000; i += 3) some.push_back(i);
  const std::vector<double> row(300, 1.25);
  for (std::uint64_t r : {3u, 0u, 39u}) series.write_row(r, row.data());
  t.write_rows(rows_of(some));
  t.write_rows(rows_of({0, 1, 2}));
  t.write_param_column("arm.link1_mass", std::vector<double>(30000, 0.25));
  f.flush();
  const auto after = uamc::storage::test::file_bytes(path);
  REQUIRE(after.size() == before.size());  // nothing allocated

  // Byte ranges of every chunk of every column.
  std::vector<std::pair<haddr_t, hsize_t>> chunks;
  std::vector<std::string> cols = {"index", "status", "outcome", "failure_time", "crc"};
  for (const auto& p : t.param_names()) cols.push_back("params/" + p);
  for (const auto& m : t.metric_names()) cols.push_back("metrics/" + m);
  for (const auto& c : cols) {
    const hid_t d = H5Dopen2(f.native_id(), ("/trials/" + c).c_str(), H5P_DEFAULT);
    REQUIRE(d >= 0);
    const hid_t space = H5Dget_space(d);
    hsize_t nchunks = 0;
    REQUIRE(H5Dget_num_chunks(d, space, &nchunks) >= 0);
    REQUIRE(nchunks == 4);  // 30000 rows in chunks of 8192, all allocated at creation
    for (hsize_t k = 0; k < nchunks; ++k) {
      hsize_t offset = 0, size = 0;
      unsigned mask = 0;
      haddr_t addr = 0;
      REQUIRE(H5Dget_chunk_info(d, space, k, &offset, &mask, &addr, &size) >= 0);
      chunks.emplace_back(addr, size);
    }
    H5Sclose(space);
    H5Dclose(d);
  }
  {
    const hid_t d = H5Dopen2(f.native_id(), "/timeseries/p", H5P_DEFAULT);
    const hid_t space = H5Dget_space(d);
    hsize_t nchunks = 0;
    REQUIRE(H5Dget_num_chunks(d, space, &nchunks) >= 0);
    REQUIRE(nchunks == 40);
    for (hsize_t k = 0; k < nchunks; ++k) {
      hsize_t offset[3] = {0, 0, 0}, size = 0;
      unsigned mask = 0;
      haddr_t addr = 0;
      REQUIRE(H5Dget_chunk_info(d, space, k, offset, &mask, &addr, &size) >= 0);
      chunks.emplace_back(addr, size);
    }
    H5Sclose(space);
    H5Dclose(d);
  }
  std::size_t changed = 0, outside = 0;
  for (std::size_t b = 0; b < before.size(); ++b) {
    if (before[b] == after[b]) continue;
    ++changed;
    const bool inside = std::any_of(chunks.begin(), chunks.end(),
                                    [&](const auto& c) { return b >= c.first && b < c.first + c.second; });
    if (!inside) ++outside;
  }
  REQUIRE(changed > 100000);  // the rows did land in the file
  REQUIRE(outside == 0);
}

TEST_CASE("Merging trial tables copies rows done only in the source and reports conflicts", "[storage][trials]") {
  const std::string pa = temp_file("merge_a"), pb = temp_file("merge_b");
  H5File fa = H5File::create(pa, false), fb = H5File::create(pb, false);
  TrialTable a = TrialTable::create(fa, "/trials", spec(100));
  // Shard b lists its columns in another order: merge maps them by name.
  auto sb = spec(100);
  std::reverse(sb.params.begin(), sb.params.end());
  TrialTable b = TrialTable::create(fb, "/trials", sb);
  a.write_rows(rows_of({0, 1, 2, 3}));
  std::vector<TrialRow> brows;
  for (std::int64_t i : {2, 3, 50, 51, 99}) {
    TrialRow r = expected_row(i);
    std::reverse(r.params.begin(), r.params.end());
    if (i == 3) r.metrics[2] += 1.0;  // a conflicting duplicate
    brows.push_back(r);
  }
  b.write_rows(brows);
  const MergeReport rep = a.merge_from(b);
  REQUIRE(rep.copied == 3);
  REQUIRE(rep.identical == 1);
  REQUIRE(rep.conflicting == std::vector<std::int64_t>{3});
  std::vector<bool> written(100, false);
  for (int i : {0, 1, 2, 3, 50, 51, 99}) written[i] = true;
  check_table(a, written);
  REQUIRE(same_row(a.read_row(3), expected_row(3)));  // this table's row is kept

  auto other = spec(100);
  other.metrics.pop_back();
  H5File fc = H5File::create(temp_file("merge_c"), false);
  TrialTable c = TrialTable::create(fc, "/trials", other);
  REQUIRE_THROWS_AS(a.merge_from(c), StorageError);
  TrialTable d = TrialTable::create(fc, "/short/trials", spec(99));
  REQUIRE_THROWS_AS(a.merge_from(d), StorageError);
}

TEST_CASE("Trial tables live under any group prefix such as the held-out tables of a tuning file",
          "[storage][trials]") {
  const std::string path = temp_file("trials_heldout");
  {
    H5File f = H5File::create(path, false);
    TrialTable start = TrialTable::create(f, "/heldout/start/trials", spec(50));
    TrialTable best = TrialTable::create(f, "/heldout/best/trials", spec(50));
    start.write_rows(rows_of({0, 1}));
    best.write_rows(rows_of({2}));
    f.create_group("/heldout/comparison");
    f.set_attr("/heldout/comparison", "p95_rms_pos_err", std::vector<double>{0.1, 0.2, -0.05, 0.01});
  }
  H5File f = H5File::open_ro(path);
  REQUIRE(TrialTable::open(f, "/heldout/start/trials").n_done() == 2);
  REQUIRE(TrialTable::open(f, "heldout/best/trials").status()[2] == 1);
  REQUIRE(f.list("/heldout") == std::vector<std::string>{"start", "best", "comparison"});
  REQUIRE(f.list("/heldout/start/trials") ==
          std::vector<std::string>{"index", "status", "outcome", "failure_time", "crc", "params", "metrics"});
  REQUIRE_THROWS_AS(TrialTable::open(f, "/heldout/none"), StorageError);
  std::string out;
  REQUIRE(uamc::storage::test::h5dump_header(path, out) == 0);
}
