// A fixed-size float64 array of rows written one row at a time in any order: shape
// (n_rows, ...row_shape), chunked one row per chunk, shuffle + deflate, fill value NaN.
// Used for the down-sampled time series of selected campaign trials (docs/FORMAT.md,
// /timeseries), so that memory holds one row per worker, not the whole array.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "storage/h5file.h"

namespace uamc::storage {

class RowArray {
 public:
  static RowArray create(H5File& file, const std::string& path, std::uint64_t n_rows, const Dims& row_shape,
                         const DatasetMeta& meta);
  static RowArray open(H5File& file, const std::string& path);
  RowArray(RowArray&&) noexcept;
  RowArray& operator=(RowArray&&) noexcept;
  ~RowArray();
  std::uint64_t n_rows() const;
  std::uint64_t row_size() const;  // doubles per row
  /// Writes row `i` (row_size() doubles).
  void write_row(std::uint64_t i, const double* data);

 private:
  struct Impl;
  explicit RowArray(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace uamc::storage
