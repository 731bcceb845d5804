// Crash-tolerant table of per-trial results (`/trials` of a campaign file, and the held-out
// tables of a tuning file; docs/FORMAT.md). Storage-generic: rows are indexed by an integer,
// columns are named float64 datasets in two subgroups (params/, metrics/) plus
//   index (int64, 0..N-1), status (int8: 0 not written, 1 complete), outcome (int32, with
//   the attribute outcome_names given by the caller), failure_time (float64, s), crc (int64:
//   CRC-32 of the row's values, written with them; damaged_rows() checks it).
// One 1-D dataset per column, so `h5read(file, '/trials/metrics/rms_pos_err')` works.
//
// Crash-safety design
// -------------------
// * Every column has its final size from creation: chunked, no filters, storage allocated at
//   creation (H5D_ALLOC_TIME_EARLY) and filled (NaN for float columns, 0 for status, the
//   caller's not-run code for outcome). `create` flushes. Writing rows afterwards only
//   overwrites raw bytes inside chunks that already exist: no chunk is allocated, no B-tree
//   node, object header or heap changes, the file does not grow. (Object modification times
//   are not tracked, so not even a time stamp changes.) A test checks that only bytes inside
//   the columns' chunks differ after writing rows.
// * `write_rows` writes every data column (params, metrics, outcome, failure_time) for the
//   rows, flushes, then writes status = 1 for them and flushes again. Raw data reaches the
//   file before the status that vouches for it.
// * The metadata cache of writable files never evicts between flushes (h5file.cpp).
//
// Guarantee: if the process is killed (SIGKILL, crash, OOM killer) at any moment after
// `create` returned, the file opens read-write, its layout is intact, and every row whose
// status is 1 holds exactly the values written for it. Rows with status 0 may hold stale or
// partial data and must be rewritten (they are, by a resumed run). With Durability::power_loss
// the same holds after an OS crash or power cut (each flush is followed by fsync).
// Not guaranteed: a kill *during* `create` (before it returns) can leave an unreadable file,
// so callers should create the whole file, then start trials (or create it under a temporary
// name and rename it); Durability::process_crash does not survive an OS crash; attribute or
// other metadata changes made to the same file between flushes (e.g. a `complete` flag) are
// subject to the weaker guarantee of those operations (a kill during their flush).
//
// Not thread-safe: one thread writes (e.g. the campaign's main thread collecting results).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "storage/h5file.h"

namespace uamc::storage {

struct ColumnSpec {
  std::string name;  // dataset name (no '/')
  DatasetMeta meta;
};

struct TrialTableSpec {
  std::int64_t n_rows = 0;
  std::vector<ColumnSpec> params;
  std::vector<ColumnSpec> metrics;
  std::vector<std::string> outcome_names;  // attribute of `outcome`, index = code
  std::int32_t not_run_outcome = 0;        // fill value of `outcome`
};

/// One complete row. `params` and `metrics` are in the table's column order
/// (param_names(), metric_names()).
struct TrialRow {
  std::int64_t index = 0;
  std::int32_t outcome = 0;
  double failure_time = 0.0;
  std::vector<double> params;
  std::vector<double> metrics;
};

struct MergeReport {
  std::int64_t copied = 0;                 // rows done in the source only, now written here
  std::int64_t identical = 0;              // rows done in both, bit-identical
  std::vector<std::int64_t> conflicting;   // rows done in both that differ (this table kept)
};

class TrialTable {
 public:
  /// Creates `group` with every column (see above) and flushes. The file must be writable.
  static TrialTable create(H5File& file, const std::string& group, const TrialTableSpec& spec);
  /// Opens an existing table (read-only or writable, as the file is); column order is the
  /// order of creation.
  static TrialTable open(H5File& file, const std::string& group);

  TrialTable(TrialTable&&) noexcept;
  TrialTable& operator=(TrialTable&&) noexcept;
  ~TrialTable();

  std::int64_t n_rows() const;
  const std::string& group() const;
  const std::vector<std::string>& param_names() const;
  const std::vector<std::string>& metric_names() const;
  const std::vector<std::string>& outcome_names() const;
  std::int32_t not_run_outcome() const;
  std::size_t param_column(const std::string& name) const;   // position in param_names()
  std::size_t metric_column(const std::string& name) const;  // position in metric_names()

  /// Writes rows at their indices (any order, any subset; each index at most once per call),
  /// commits them as described above. Rows are grouped into runs of consecutive indices:
  /// one HDF5 write per column per call.
  void write_rows(const std::vector<TrialRow>& rows, Durability durability = Durability::process_crash);

  /// Overwrites a whole params column (e.g. the sampled design, written before any trial
  /// runs) and flushes. Does not touch status.
  void write_param_column(const std::string& name, const std::vector<double>& values);

  std::vector<std::uint8_t> status() const;  // 0 or 1 per row
  /// Rows marked done whose values do not match their CRC-32 (the `crc` column, written with
  /// the row), and rows whose status is neither 0 nor 1: rows changed after they were
  /// written. Tables of older files have no `crc` column: only the status is checked.
  std::vector<std::int64_t> damaged_rows() const;
  bool has_checksums() const;
  std::int64_t n_done() const;
  std::vector<std::int64_t> read_index() const;
  std::vector<std::int32_t> read_outcome() const;
  std::vector<double> read_failure_time() const;
  std::vector<double> read_param(const std::string& name) const;
  std::vector<double> read_metric(const std::string& name) const;
  TrialRow read_row(std::int64_t index) const;

  /// Copies into this table every row that is done in `other` and not here (checking first
  /// that both have the same rows, the same column names, possibly in another order, and the
  /// same outcome names; StorageError otherwise). Rows done in both are compared bit for bit.
  MergeReport merge_from(const TrialTable& other, Durability durability = Durability::process_crash);

 private:
  struct Impl;
  explicit TrialTable(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace uamc::storage
