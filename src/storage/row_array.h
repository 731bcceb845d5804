// A fixed-size float64 array written one row at a time in any order: shape
// (n_rows, ...row_shape), one chunk per row, fill value NaN (rows not written read as NaN).
// Used for the down-sampled time series of selected campaign trials (docs/FORMAT.md,
// /timeseries), so that memory holds one row per worker, not the whole array.
//
// Crash safety: by default the array is uncompressed with every chunk allocated at creation
// (like TrialTable's columns), so writing a row changes no metadata and an array in a
// campaign file does not weaken the trial table's guarantee (trial_table.h) when the process
// is killed. `compress = true` (shuffle + deflate 4) makes the file smaller, but each row
// write then allocates its chunk (metadata changes, flushed with the next flush), so a kill
// during such a flush may damage the file: use it only for arrays written when no trial
// table of the same file is being filled, or when the file can be rebuilt.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "storage/h5file.h"

namespace uamc::storage {

class RowArray {
 public:
  static RowArray create(H5File& file, const std::string& path, std::uint64_t n_rows, const Dims& row_shape,
                         const DatasetMeta& meta, bool compress = false);
  static RowArray open(H5File& file, const std::string& path);
  RowArray(RowArray&&) noexcept;
  RowArray& operator=(RowArray&&) noexcept;
  ~RowArray();
  std::uint64_t n_rows() const;
  std::uint64_t row_size() const;  // doubles per row
  Dims row_shape() const;
  /// Writes row `i` (row_size() doubles). Not flushed: the caller flushes (e.g. with the
  /// trial rows of the same trials, see TrialTable::write_rows).
  void write_row(std::uint64_t i, const double* data);
  std::vector<double> read_row(std::uint64_t i) const;

 private:
  struct Impl;
  explicit RowArray(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace uamc::storage
