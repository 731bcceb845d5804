// Extendible table, one row appended at a time (e.g. a tuner's `/evaluations`,
// docs/FORMAT.md). Columns are named float64 or int64 1-D datasets under one group; a name
// may contain '/' to place the column in a subgroup ("gains/k_p", "stats/failure_rate").
// Each column is chunked (no filters) and extendible; every `append` extends all columns by
// one row, writes the row and its CRC-32 (the table's own `crc` column, not one of its
// columns(): a column may not be named crc), and flushes. damaged_rows() checks them.
//
// Crash tolerance (weaker than TrialTable's, because appending changes metadata): the
// metadata cache of writable files never evicts between flushes (h5file.cpp), so a kill
// between two appends leaves the file as the last flush wrote it. A kill *during* the flush
// of an append can leave that flush half written, so an append is two flushes: the row's
// data, then its commit (the group's `rows` attribute, one value rewritten in place). The row
// count on reopen is the committed count (at most the shortest column): a row not committed
// is not a row, and the next append trims and rewrites it. The chunk index of each column is
// built at creation, so no append's flush carries the creation of an index (a kill there left
// an unreadable table). A test kills appending processes repeatedly and reopens the file.
// HDF5 1.10 guarantees crash-consistent appends only in SWMR mode, which needs the 1.10 file
// format and is therefore not used (docs/FORMAT.md: default bounds).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "storage/h5file.h"

namespace uamc::storage {

enum class ColumnType { float64, int64 };

struct AppendColumn {
  std::string name;  // relative to the table's group; may contain '/'
  ColumnType type = ColumnType::float64;
  DatasetMeta meta;
};

class AppendTable {
 public:
  /// Creates the columns (empty) under `group` and flushes.
  static AppendTable create(H5File& file, const std::string& group, const std::vector<AppendColumn>& columns,
                            std::size_t chunk_rows = 256);
  /// Opens an existing table for reading or further appends. `columns` lists the column names
  /// expected (in the order `append` takes them); every one must exist with its type.
  static AppendTable open(H5File& file, const std::string& group, const std::vector<AppendColumn>& columns);
  /// Opens an existing table discovering its columns: every dataset below `group`, in creation
  /// order (subgroups in place of their first column), floating point as float64, integers as int64.
  static AppendTable open(H5File& file, const std::string& group);

  AppendTable(AppendTable&&) noexcept;
  AppendTable& operator=(AppendTable&&) noexcept;
  ~AppendTable();

  std::int64_t rows() const;
  const std::vector<AppendColumn>& columns() const;
  std::vector<std::string> float_columns() const;  // names, in the order append() takes them
  std::vector<std::string> int_columns() const;

  /// Appends one row: `float_values` for the float64 columns and `int_values` for the int64
  /// columns, each in column order. Flushes.
  void append(const std::vector<double>& float_values, const std::vector<std::int64_t>& int_values,
              Durability durability = Durability::process_crash);

  /// Whether the table has its `crc` column (tables written before it existed do not).
  bool has_checksums() const;
  /// The committed rows whose CRC-32 (the `crc` column: each column's 8 bytes in the order of
  /// the column names) does not match; empty without checksums.
  std::vector<std::int64_t> damaged_rows() const;

  std::vector<double> read_float(const std::string& column) const;         // rows() values
  std::vector<std::int64_t> read_int(const std::string& column) const;     // rows() values

 private:
  struct Impl;
  explicit AppendTable(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace uamc::storage
