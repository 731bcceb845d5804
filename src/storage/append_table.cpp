#include "storage/append_table.h"

#include <algorithm>
#include <cstring>
#include <limits>
#include <set>

#include "storage/checksum.h"
#include "storage/hdf5_detail.h"

namespace uamc::storage {

using namespace detail;

namespace {
constexpr const char* kRowsAttr = "rows";  // committed row count (docs/FORMAT.md)
constexpr const char* kCrcColumn = "crc";   // CRC-32 of each row (docs/FORMAT.md); absent in older tables
}  // namespace

struct AppendTable::Impl {
  FileRef file;
  bool writable = false;
  std::string group;
  std::vector<AppendColumn> columns;
  std::vector<Hid> dsets;
  Hid crc;                          // invalid in tables written before rows had checksums
  std::vector<std::size_t> by_name; // column indices sorted by name: the checksum's order
  std::int64_t rows = 0;

  void sort_by_name() {
    by_name.resize(columns.size());
    for (std::size_t c = 0; c < by_name.size(); ++c) by_name[c] = c;
    std::sort(by_name.begin(), by_name.end(), [&](std::size_t a, std::size_t b) { return columns[a].name < columns[b].name; });
  }

  /// CRC-32 of a row given as each column's 8 bytes (float64 or int64, in column order): the
  /// bytes in the order of the columns' names.
  std::int64_t row_crc(const std::vector<std::uint64_t>& bits) const {
    std::uint32_t c = 0;
    for (const std::size_t k : by_name) c = crc32(&bits[k], sizeof bits[k], c);
    return static_cast<std::int64_t>(c);
  }

  const std::string& fname() const { return file.path(); }
  std::string path(const std::string& rel) const { return join(group, rel); }

  std::size_t find(const std::string& name, ColumnType type) const {
    for (std::size_t c = 0; c < columns.size(); ++c)
      if (columns[c].name == name) {
        if (columns[c].type != type)
          throw StorageError(std::string("column is not ") + (type == ColumnType::float64 ? "float64" : "int64"),
                             fname(), path(name));
        return c;
      }
    throw StorageError("no column '" + name + "'", fname(), group);
  }

  // Rows = the committed count (the group's `rows` attribute, written after the row's data
  // was flushed), at most the shortest column: a row not committed before a crash is not a
  // row. Tables written before the attribute existed count the shortest column.
  void count_rows() {
    rows = std::numeric_limits<std::int64_t>::max();
    for (std::size_t c = 0; c < dsets.size(); ++c) {
      const auto e = extent(dsets[c].get(), fname(), path(columns[c].name));
      if (e.size() != 1) throw StorageError("column is not 1-D", fname(), path(columns[c].name));
      rows = std::min(rows, static_cast<std::int64_t>(e[0]));
    }
    if (crc.valid()) rows = std::min(rows, static_cast<std::int64_t>(extent(crc.get(), fname(), path(kCrcColumn))[0]));
    if (dsets.empty()) rows = 0;
    const hid_t fid = file.id();
    if (H5Aexists_by_name(fid, group.c_str(), kRowsAttr, H5P_DEFAULT) > 0) {
      Hid a = checked(H5Aopen_by_name(fid, group.c_str(), kRowsAttr, H5P_DEFAULT, H5P_DEFAULT), H5Aclose,
                      "cannot open the row count", fname(), group);
      std::int64_t committed = 0;
      check(H5Aread(a.get(), H5T_NATIVE_INT64, &committed), "cannot read the row count", fname(), group);
      if (committed < 0) throw StorageError("negative row count", fname(), group);
      rows = std::min(rows, committed);
    }
  }

  // The commit of a row: the group's `rows` attribute, one fixed-size value rewritten in place.
  void commit_rows(std::int64_t n) {
    Hid g = checked(H5Gopen2(file.id(), group.c_str(), H5P_DEFAULT), H5Gclose, "cannot open the table", fname(), group);
    Hid a;
    if (H5Aexists(g.get(), kRowsAttr) > 0) {
      a = checked(H5Aopen(g.get(), kRowsAttr, H5P_DEFAULT), H5Aclose, "cannot open the row count", fname(), group);
    } else {
      Hid space = checked(H5Screate(H5S_SCALAR), H5Sclose, "cannot create dataspace", fname(), group);
      a = checked(H5Acreate2(g.get(), kRowsAttr, H5T_STD_I64LE, space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose,
                  "cannot create the row count", fname(), group);
    }
    check(H5Awrite(a.get(), H5T_NATIVE_INT64, &n), "cannot write the row count", fname(), group);
  }
};

namespace {

std::string relative_name(const std::string& name, const std::string& file, const std::string& group) {
  if (name.empty() || name.front() == '/') throw StorageError("invalid column name '" + name + "'", file, group);
  return normalize(name, file).substr(1);
}

ColumnType type_of(hid_t dset, const std::string& file, const std::string& path) {
  Hid type = checked(H5Dget_type(dset), H5Tclose, "cannot read dataset type", file, path);
  switch (H5Tget_class(type.get())) {
    case H5T_FLOAT: return ColumnType::float64;
    case H5T_INTEGER: return ColumnType::int64;
    default: throw StorageError("column is neither floating point nor integer", file, path);
  }
}

void discover(const H5File& file, const std::string& group, const std::string& prefix,
              std::vector<AppendColumn>& out) {
  const std::string g = prefix.empty() ? group : join(group, prefix);
  for (const auto& child : file.list(g)) {
    const std::string rel = prefix.empty() ? child : prefix + "/" + child;
    if (rel == kCrcColumn) continue;  // the table's own checksum column
    const std::string p = join(group, rel);
    if (file.is_group(p)) {
      discover(file, group, rel, out);
    } else if (file.is_dataset(p)) {
      Hid d = open_dataset(file.native_id(), p, file.path());
      out.push_back({rel, type_of(d.get(), file.path(), p), file.read_meta(p)});
    }
  }
}

}  // namespace

AppendTable::AppendTable(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
AppendTable::AppendTable(AppendTable&&) noexcept = default;
AppendTable& AppendTable::operator=(AppendTable&&) noexcept = default;
AppendTable::~AppendTable() = default;

AppendTable AppendTable::create(H5File& file, const std::string& group, const std::vector<AppendColumn>& columns,
                                std::size_t chunk_rows) {
  init_thread();
  if (!file.is_open() || !file.writable()) throw StorageError("file is not open for writing", file.path());
  auto impl = std::make_unique<Impl>();
  impl->group = normalize(group, file.path());
  const std::string& fname = file.path();
  if (chunk_rows == 0) throw StorageError("chunk_rows must be positive", fname, impl->group);
  if (file.has(impl->group)) throw StorageError("already exists", fname, impl->group);
  std::set<std::string> seen;
  for (auto c : columns) {
    c.name = relative_name(c.name, fname, impl->group);
    if (!seen.insert(c.name).second) throw StorageError("duplicate column '" + c.name + "'", fname, impl->group);
    if (c.name == kCrcColumn) throw StorageError("the column name 'crc' is the table's own", fname, impl->group);
    impl->columns.push_back(std::move(c));
  }
  impl->file = FileRef(file.native_id(), fname);
  impl->writable = true;
  ensure_group(file.native_id(), impl->group, fname);
  // The commit attribute is created first, so it sits in the group header's first chunk and
  // later link messages (the columns) never move it.
  impl->commit_rows(0);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::int64_t zero = 0;
  for (const auto& c : impl->columns) {
    // No filters: a chunk keeps its size and address when rows are added to it, so appends
    // never free and reuse file space.
    DatasetLayout l;
    l.dims = {0};
    l.maxdims = {H5S_UNLIMITED};
    l.chunk = {chunk_rows};
    const bool f = c.type == ColumnType::float64;
    l.fill = f ? static_cast<const void*>(&nan) : static_cast<const void*>(&zero);
    impl->dsets.push_back(create_dataset(file.native_id(), impl->path(c.name), f ? H5T_IEEE_F64LE : H5T_STD_I64LE,
                                         f ? H5T_NATIVE_DOUBLE : H5T_NATIVE_INT64, l, c.meta, fname));
  }
  {
    DatasetLayout l;
    l.dims = {0};
    l.maxdims = {H5S_UNLIMITED};
    l.chunk = {chunk_rows};
    l.fill = &zero;
    impl->crc = create_dataset(file.native_id(), impl->path(kCrcColumn), H5T_STD_I64LE, H5T_NATIVE_INT64, l,
                               {"1", "CRC-32 of the row: each column's 8 bytes in the order of the column names", "", ""},
                               fname);
  }
  impl->sort_by_name();
  // Prime each column's chunk index: HDF5 builds it on the first chunk written, so without
  // this the first append's flush would carry the index's creation, and a kill during that
  // flush could leave the dataset pointing at an index never written (an unreadable table,
  // found by the crash test under ASan's timing). Written here and pruned again, the index
  // stays; later appends only add entries to it.
  for (std::size_t c = 0; c <= impl->columns.size(); ++c) {  // the last: the crc column
    const hsize_t one = 1, zero_rows = 0;
    const bool is_crc = c == impl->columns.size();
    const std::string p = impl->path(is_crc ? std::string(kCrcColumn) : impl->columns[c].name);
    const hid_t d = is_crc ? impl->crc.get() : impl->dsets[c].get();
    check(H5Dset_extent(d, &one), "cannot extend column", fname, p);
    const bool f = !is_crc && impl->columns[c].type == ColumnType::float64;
    Hid mspace = checked(H5Screate_simple(1, &one, nullptr), H5Sclose, "cannot create dataspace", fname, p);
    check(H5Dwrite(d, f ? H5T_NATIVE_DOUBLE : H5T_NATIVE_INT64, mspace.get(), H5S_ALL, H5P_DEFAULT,
                   f ? static_cast<const void*>(&nan) : static_cast<const void*>(&zero)),
          "cannot write column", fname, p);
    impl->file.flush(Durability::process_crash);
    check(H5Dset_extent(d, &zero_rows), "cannot trim column", fname, p);
  }
  impl->rows = 0;
  impl->file.flush(Durability::process_crash);
  return AppendTable(std::move(impl));
}

AppendTable AppendTable::open(H5File& file, const std::string& group, const std::vector<AppendColumn>& columns) {
  init_thread();
  if (!file.is_open()) throw StorageError("file is closed", file.path());
  auto impl = std::make_unique<Impl>();
  impl->group = normalize(group, file.path());
  const std::string& fname = file.path();
  if (!file.is_group(impl->group)) throw StorageError("no table (group) here", fname, impl->group);
  impl->file = FileRef(file.native_id(), fname);
  impl->writable = file.writable();
  for (auto c : columns) {
    c.name = relative_name(c.name, fname, impl->group);
    Hid d = open_dataset(file.native_id(), impl->path(c.name), fname);
    if (type_of(d.get(), fname, impl->path(c.name)) != c.type)
      throw StorageError("column has another type than expected", fname, impl->path(c.name));
    impl->dsets.push_back(std::move(d));
    impl->columns.push_back(std::move(c));
  }
  if (file.has(impl->path(kCrcColumn))) impl->crc = open_dataset(file.native_id(), impl->path(kCrcColumn), fname);
  impl->sort_by_name();
  impl->count_rows();
  return AppendTable(std::move(impl));
}

AppendTable AppendTable::open(H5File& file, const std::string& group) {
  init_thread();
  std::vector<AppendColumn> columns;
  const std::string g = normalize(group, file.path());
  if (!file.is_group(g)) throw StorageError("no table (group) here", file.path(), g);
  discover(file, g, "", columns);
  return open(file, g, columns);
}

std::int64_t AppendTable::rows() const { return impl_->rows; }
const std::vector<AppendColumn>& AppendTable::columns() const { return impl_->columns; }

std::vector<std::string> AppendTable::float_columns() const {
  std::vector<std::string> out;
  for (const auto& c : impl_->columns)
    if (c.type == ColumnType::float64) out.push_back(c.name);
  return out;
}

std::vector<std::string> AppendTable::int_columns() const {
  std::vector<std::string> out;
  for (const auto& c : impl_->columns)
    if (c.type == ColumnType::int64) out.push_back(c.name);
  return out;
}

void AppendTable::append(const std::vector<double>& float_values, const std::vector<std::int64_t>& int_values,
                         Durability durability) {
  init_thread();
  Impl& t = *impl_;
  if (!t.writable) throw StorageError("the table's file is open read-only", t.fname(), t.group);
  std::size_t nf = 0, ni = 0;
  for (const auto& c : t.columns) (c.type == ColumnType::float64 ? nf : ni)++;
  if (float_values.size() != nf || int_values.size() != ni)
    throw StorageError("append needs " + std::to_string(nf) + " float and " + std::to_string(ni) +
                           " integer values, got " + std::to_string(float_values.size()) + " and " +
                           std::to_string(int_values.size()),
                       t.fname(), t.group);
  const hsize_t row = static_cast<hsize_t>(t.rows), new_rows = row + 1, one = 1;
  Hid mspace = checked(H5Screate_simple(1, &one, nullptr), H5Sclose, "cannot create dataspace", t.fname(), t.group);
  // Each column's 8 bytes, in column order; the checksum takes them in name order.
  std::vector<std::uint64_t> bits(t.columns.size());
  for (std::size_t c = 0, f = 0, i = 0; c < t.columns.size(); ++c) {
    if (t.columns[c].type == ColumnType::float64) std::memcpy(&bits[c], &float_values[f++], sizeof bits[c]);
    else std::memcpy(&bits[c], &int_values[i++], sizeof bits[c]);
  }
  const std::int64_t crc = t.row_crc(bits);
  for (std::size_t c = 0; c <= t.columns.size(); ++c) {  // the last: the crc column (when the table has one)
    const bool is_crc = c == t.columns.size();
    if (is_crc && !t.crc.valid()) break;
    const std::string p = t.path(is_crc ? std::string(kCrcColumn) : t.columns[c].name);
    const hid_t d = is_crc ? t.crc.get() : t.dsets[c].get();
    // Setting the extent also trims a column left longer by an interrupted append.
    check(H5Dset_extent(d, &new_rows), "cannot extend column", t.fname(), p);
    Hid fspace = checked(H5Dget_space(d), H5Sclose, "cannot read dataset shape", t.fname(), p);
    check(H5Sselect_hyperslab(fspace.get(), H5S_SELECT_SET, &row, nullptr, &one, nullptr), "cannot select row",
          t.fname(), p);
    const bool f = !is_crc && t.columns[c].type == ColumnType::float64;
    const void* value = is_crc ? static_cast<const void*>(&crc) : static_cast<const void*>(&bits[c]);
    check(H5Dwrite(d, f ? H5T_NATIVE_DOUBLE : H5T_NATIVE_INT64, mspace.get(), fspace.get(), H5P_DEFAULT, value),
          "cannot write row", t.fname(), p);
  }
  // Two flushes: the row's data, then its commit. A kill between them, or during either,
  // leaves the committed count of the last complete row; the next append trims and rewrites.
  t.file.flush(durability);
  t.commit_rows(static_cast<std::int64_t>(new_rows));
  t.file.flush(durability);
  t.rows = static_cast<std::int64_t>(new_rows);
}

std::vector<double> AppendTable::read_float(const std::string& column) const {
  init_thread();
  const std::size_t c = impl_->find(relative_name(column, impl_->fname(), impl_->group), ColumnType::float64);
  // The committed rows only: an uncommitted row's chunk may lie past the file's stored
  // end-of-allocation (h5file.cpp: open_rw), and a reader must not touch it.
  return read_1d_prefix<double>(impl_->dsets[c].get(), static_cast<std::uint64_t>(impl_->rows), impl_->fname(),
                              impl_->path(impl_->columns[c].name));
}

std::vector<std::int64_t> AppendTable::read_int(const std::string& column) const {
  init_thread();
  const std::size_t c = impl_->find(relative_name(column, impl_->fname(), impl_->group), ColumnType::int64);
  // The committed rows only: an uncommitted row's chunk may lie past the file's stored
  // end-of-allocation (h5file.cpp: open_rw), and a reader must not touch it.
  return read_1d_prefix<std::int64_t>(impl_->dsets[c].get(), static_cast<std::uint64_t>(impl_->rows), impl_->fname(),
                              impl_->path(impl_->columns[c].name));
}

bool AppendTable::has_checksums() const { return impl_->crc.valid(); }

std::vector<std::int64_t> AppendTable::damaged_rows() const {
  init_thread();
  const Impl& t = *impl_;
  std::vector<std::int64_t> bad;
  if (!t.crc.valid()) return bad;
  const auto n = static_cast<std::uint64_t>(t.rows);
  std::vector<std::vector<std::uint64_t>> cols;
  for (std::size_t c = 0; c < t.columns.size(); ++c) {
    const std::string p = t.path(t.columns[c].name);
    std::vector<std::uint64_t> v(n);
    if (t.columns[c].type == ColumnType::float64) {
      const auto d = read_1d_prefix<double>(t.dsets[c].get(), n, t.fname(), p);
      if (n) std::memcpy(v.data(), d.data(), n * sizeof(double));
    } else {
      const auto d = read_1d_prefix<std::int64_t>(t.dsets[c].get(), n, t.fname(), p);
      if (n) std::memcpy(v.data(), d.data(), n * sizeof(std::int64_t));
    }
    cols.push_back(std::move(v));
  }
  const auto crc = read_1d_prefix<std::int64_t>(t.crc.get(), n, t.fname(), t.path(kCrcColumn));
  std::vector<std::uint64_t> bits(t.columns.size());
  for (std::uint64_t r = 0; r < n; ++r) {
    for (std::size_t c = 0; c < cols.size(); ++c) bits[c] = cols[c][r];
    if (t.row_crc(bits) != crc[r]) bad.push_back(static_cast<std::int64_t>(r));
  }
  return bad;
}

}  // namespace uamc::storage
