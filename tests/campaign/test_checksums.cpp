// Fault 6 of issue 11: a single byte changed in a partial result file (a completed row's
// metric or parameter, an outcome or status byte, a stored series, the stored campaign or
// scenario text) is found by its checksum on resume (and by check, merge and report, which
// call the same verify_result_file), and the damaged trials are named.
#include <catch2/catch.hpp>
#include <hdf5.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "cluster/merge.h"
#include "campaign/runner.h"
#include "campaign_fixture.h"

using namespace uamc;
using namespace uamc::testing;
namespace fs = std::filesystem;

namespace {

/// 12 trials of 0.5 s, every trial's series kept; interrupted after its first flushed
/// batch (8 trials done, 4 not).
Campaign small() {
  return load_campaign_from_text(campaign_text(12, "random", 1) + "set:\n  run.duration: 0.5\n", "test.yaml", kScenario, "s.yaml");
}

RunSummary run(const Campaign& c, const std::string& out, bool resume, bool stop_after_first_flush) {
  static std::atomic<bool> stop{false};
  stop.store(false);
  RunOptions o;
  o.output = out;
  o.resume = resume;
  o.threads = 1;
  o.progress = false;
  o.cancel = &stop;
  o.flush_period_s = 1e9;  // the first flush is the first batch of 8, however slow the build
  if (stop_after_first_flush) o.on_flush = [](std::int64_t) { stop.store(true); };
  return run_campaign(c, o);
}

/// The partial file, written once for every test case of this file.
const std::string& partial_file() {
  static const std::string path = [] {
    const std::string d = temp_dir();
    const RunSummary s = run(small(), d + "/r.h5", false, true);
    REQUIRE_FALSE(s.complete);
    REQUIRE(s.done == 8);
    return s.final_path;
  }();
  return path;
}

/// File offset of element `element` (of `elem_size` bytes) of the chunk holding `coord`.
std::uint64_t offset_of(const std::string& file, const std::string& dataset, std::vector<hsize_t> coord,
                        std::uint64_t element, std::size_t elem_size) {
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  const hid_t d = H5Dopen2(f, dataset.c_str(), H5P_DEFAULT);
  REQUIRE(d >= 0);
  unsigned mask = 0;
  haddr_t addr = 0;
  hsize_t size = 0;
  REQUIRE(H5Dget_chunk_info_by_coord(d, coord.data(), &mask, &addr, &size) >= 0);
  H5Dclose(d);
  H5Fclose(f);
  return addr + element * elem_size;
}

std::string bytes_of(const std::string& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

/// File offset of the only occurrence of `text` in the file.
std::uint64_t offset_of_text(const std::string& file, const std::string& text) {
  const std::string b = bytes_of(file);
  const std::size_t at = b.find(text);
  REQUIRE(at != std::string::npos);
  REQUIRE(b.find(text, at + 1) == std::string::npos);
  return at;
}

/// A copy of the partial file with the byte at `offset` set to `value` (or XOR 1 when -1).
std::string damaged_copy(const std::string& name, std::uint64_t offset, int value = -1) {
  const std::string out = fs::path(partial_file()).parent_path() / (name + ".h5.part");
  std::string b = bytes_of(partial_file());
  REQUIRE(offset < b.size());
  const char before = b[offset];
  b[offset] = value < 0 ? static_cast<char>(b[offset] ^ 1) : static_cast<char>(value);
  REQUIRE(b[offset] != before);
  std::ofstream(out, std::ios::binary) << b;
  return out;
}

/// What verify_result_file says of a file ("" when nothing is damaged).
std::string damage_of(const std::string& path) {
  storage::H5File f = storage::H5File::open_ro(path);
  try {
    verify_result_file(f);
  } catch (const DamagedFile& e) {
    return e.what();
  }
  return "";
}

/// Resumes the damaged copy (renamed as the .part of its output): refused, DamagedFile.
std::string resume_message(const std::string& part) {
  const std::string out = part.substr(0, part.size() - 5);
  try {
    run(small(), out, true, false);
  } catch (const DamagedFile& e) {
    return e.what();
  }
  return "(resumed)";
}

void require_detected(const std::string& part, const std::string& what) {
  INFO(part);
  CHECK_THAT(damage_of(part), Catch::Contains(what));
  CHECK_THAT(resume_message(part), Catch::Contains("damaged records") && Catch::Contains(what));
}

}  // namespace

TEST_CASE("an undamaged partial file verifies and resumes to complete", "[integrity][checksums]") {
  CHECK(damage_of(partial_file()).empty());
  const std::string copy = fs::path(partial_file()).parent_path() / "clean.h5";
  fs::copy_file(partial_file(), copy + ".part", fs::copy_options::overwrite_existing);
  const RunSummary s = run(small(), copy, true, false);
  CHECK(s.complete);
  CHECK(damage_of(copy).empty());  // complete, with the worst_k rows replayed
}

TEST_CASE("a byte changed in a completed row's metric is found and the trial named", "[integrity][checksums]") {
  require_detected(damaged_copy("metric", offset_of(partial_file(), "/trials/metrics/rms_pos_err", {0}, 2, 8)),
                   "trial 2 of /trials");
}

TEST_CASE("a byte changed in a completed row's parameter is found and the trial named", "[integrity][checksums]") {
  require_detected(damaged_copy("param", offset_of(partial_file(), "/trials/params/vehicle.mass", {0}, 5, 8)),
                   "trial 5 of /trials");
}

TEST_CASE("a byte changed in a completed row's outcome is found and the trial named", "[integrity][checksums]") {
  require_detected(damaged_copy("outcome", offset_of(partial_file(), "/trials/outcome", {0}, 3, 4)), "trial 3 of /trials");
}

TEST_CASE("a status byte changed (not run marked done, done marked with a bad value) is found", "[integrity][checksums]") {
  require_detected(damaged_copy("status_on", offset_of(partial_file(), "/trials/status", {0}, 10, 1), 1), "trial 10 of /trials");
  require_detected(damaged_copy("status_bad", offset_of(partial_file(), "/trials/status", {0}, 4, 1), 0x41), "trial 4 of /trials");
}

TEST_CASE("a byte changed in a stored time series is found and its trial named", "[integrity][checksums]") {
  require_detected(damaged_copy("series", offset_of(partial_file(), "/timeseries/pos_err", {1, 0}, 3, 8)),
                   "the time series of trial 1 in /timeseries");
}

TEST_CASE("a byte changed in the stored campaign or scenario text is found and named", "[integrity][checksums]") {
  // Flow-style lines occur in the sources only (the resolved texts are emitted in block style).
  require_detected(damaged_copy("scenario_text", offset_of_text(partial_file(), "{kind: sinusoid") + 3),
                   "the stored text /scenario_source");
  require_detected(damaged_copy("campaign_text", offset_of_text(partial_file(), "{path: vehicle.mass") + 3),
                   "the stored text /campaign_source");
}

/// A copy of the partial file with the int64 root attribute `name` changed to `value` in
/// place by HDF5 itself (as an edit with any HDF5 tool would: nothing else changes).
std::string attr_changed_copy(const std::string& name, std::int64_t value) {
  const std::string out = fs::path(partial_file()).parent_path() / ("attr_" + name + ".h5.part");
  fs::copy_file(partial_file(), out, fs::copy_options::overwrite_existing);
  const hid_t f = H5Fopen(out.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  REQUIRE(f >= 0);
  const hid_t a = H5Aopen(f, name.c_str(), H5P_DEFAULT);
  REQUIRE(a >= 0);
  std::int64_t before = 0;
  REQUIRE(H5Aread(a, H5T_NATIVE_INT64, &before) >= 0);
  REQUIRE(before != value);
  REQUIRE(H5Awrite(a, H5T_NATIVE_INT64, &value) >= 0);
  H5Aclose(a);
  H5Fclose(f);
  return out;
}

TEST_CASE("a changed end-of-run or seed attribute (complete, seed, n_trials) is found by the root attributes' checksum",
          "[integrity][checksums]") {
  require_detected(attr_changed_copy("complete", 1), "the root attributes");  // a partial file claiming to be complete
  require_detected(attr_changed_copy("seed", 8), "the root attributes");
  require_detected(attr_changed_copy("n_trials", 11), "the root attributes");
}

TEST_CASE("merge refuses a shard with a changed byte and names its damaged trial", "[integrity][checksums]") {
  const std::string d = temp_dir();
  const Campaign c = small();
  for (std::int64_t i = 0; i < 2; ++i) {
    RunOptions o;
    o.output = d + "/p" + std::to_string(i) + ".h5";
    o.threads = 1;
    o.progress = false;
    o.shard = {i, 2};
    REQUIRE(run_campaign(c, o).complete);
  }
  const std::string p1 = d + "/p1.h5";
  const std::uint64_t at = offset_of(p1, "/trials/metrics/max_pos_err", {0}, 3, 8);
  std::string b = bytes_of(p1);
  b[at] = static_cast<char>(b[at] ^ 1);
  std::ofstream(p1, std::ios::binary | std::ios::trunc) << b;
  MergeOptions m;
  m.inputs = {d + "/p0.h5", p1};
  m.output = d + "/m.h5";
  m.threads = 1;
  std::string msg;
  try {
    merge_shards(m);
  } catch (const DamagedFile& e) {
    msg = e.what();
  }
  CHECK_THAT(msg, Catch::Contains(p1) && Catch::Contains("trial 3 of /trials"));
  CHECK_FALSE(fs::exists(d + "/m.h5"));
  fs::remove_all(d);
}
