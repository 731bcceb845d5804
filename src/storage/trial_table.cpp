#include "storage/trial_table.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <numeric>
#include <set>

#include "storage/checksum.h"
#include "storage/hdf5_detail.h"

namespace uamc::storage {

using namespace detail;

namespace {

constexpr hsize_t kChunkRows = 8192;  // 64 KiB of float64 per chunk

void check_column_names(const std::vector<ColumnSpec>& cols, const std::string& file, const std::string& group) {
  std::set<std::string> seen;
  for (const auto& c : cols) {
    if (c.name.empty() || c.name == "." || c.name == ".." || c.name.find('/') != std::string::npos)
      throw StorageError("invalid column name '" + c.name + "' (empty, '.', '..' or containing '/')", file, group);
    if (!seen.insert(c.name).second) throw StorageError("duplicate column name '" + c.name + "'", file, group);
  }
}

template <class T>
T read_one(hid_t dset, std::int64_t i, const std::string& file, const std::string& path) {
  Hid fspace = checked(H5Dget_space(dset), H5Sclose, "cannot read dataset shape", file, path);
  const hsize_t start = static_cast<hsize_t>(i), count = 1;
  check(H5Sselect_hyperslab(fspace.get(), H5S_SELECT_SET, &start, nullptr, &count, nullptr), "cannot select row",
        file, path);
  Hid mspace = checked(H5Screate_simple(1, &count, nullptr), H5Sclose, "cannot create dataspace", file, path);
  T v{};
  check(H5Dread(dset, mem_type<T>(), mspace.get(), fspace.get(), H5P_DEFAULT, &v), "cannot read row", file, path);
  return v;
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

/// CRC-32 of a row's values (index, outcome, failure_time, params, metrics, in that order).
std::int64_t row_crc(const TrialRow& r) {
  std::uint32_t c = crc32(&r.index, sizeof r.index);
  c = crc32(&r.outcome, sizeof r.outcome, c);
  c = crc32(&r.failure_time, sizeof r.failure_time, c);
  c = crc32(r.params.data(), r.params.size() * sizeof(double), c);
  c = crc32(r.metrics.data(), r.metrics.size() * sizeof(double), c);
  return c;
}

}  // namespace

struct TrialTable::Impl {
  FileRef file;
  bool writable = false;
  std::string group;
  std::int64_t n = 0;
  std::vector<std::string> param_names, metric_names, outcome_names;
  std::int32_t not_run = 0;
  Hid index, status, outcome, failure_time, crc;  // crc: absent (invalid) in older files
  std::vector<Hid> params, metrics;

  const std::string& fname() const { return file.path(); }
  std::string path(const std::string& rel) const { return join(group, rel); }

  void require_writable() const {
    if (!writable) throw StorageError("the table's file is open read-only", fname(), group);
  }

  template <class T>
  std::vector<T> read_column(const Hid& d, const std::string& rel) const {
    init_thread();
    return read_1d<T>(d.get(), fname(), path(rel));
  }
};

TrialTable::TrialTable(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
TrialTable::TrialTable(TrialTable&&) noexcept = default;
TrialTable& TrialTable::operator=(TrialTable&&) noexcept = default;
TrialTable::~TrialTable() = default;

TrialTable TrialTable::create(H5File& file, const std::string& group, const TrialTableSpec& spec) {
  init_thread();
  if (!file.is_open() || !file.writable()) throw StorageError("file is not open for writing", file.path());
  auto impl = std::make_unique<Impl>();
  impl->group = normalize(group, file.path());
  const std::string& fname = file.path();
  const hid_t fid = file.native_id();
  if (spec.n_rows < 0) throw StorageError("negative number of rows", fname, impl->group);
  check_column_names(spec.params, fname, impl->group + "/params");
  check_column_names(spec.metrics, fname, impl->group + "/metrics");
  if (file.has(impl->group)) throw StorageError("already exists", fname, impl->group);
  impl->file = FileRef(fid, fname);
  impl->writable = true;
  impl->n = spec.n_rows;
  impl->outcome_names = spec.outcome_names;
  impl->not_run = spec.not_run_outcome;
  ensure_group(fid, impl->group, fname);

  const hsize_t n = static_cast<hsize_t>(spec.n_rows);
  auto layout = [&](const void* fill) {
    DatasetLayout l;
    l.dims = {n};
    l.chunk = {std::clamp<hsize_t>(n, 1, kChunkRows)};
    l.compress = false;
    l.alloc_early = true;
    l.fill = fill;
    return l;
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::int64_t zero64 = 0;
  const std::int8_t zero8 = 0;
  const std::int32_t not_run = spec.not_run_outcome;

  impl->index = create_dataset(fid, impl->path("index"), H5T_STD_I64LE, H5T_NATIVE_INT64, layout(&zero64),
                               {"1", "trial index 0..N-1", "", ""}, fname);
  std::vector<std::int64_t> idx(n);
  std::iota(idx.begin(), idx.end(), std::int64_t{0});
  if (n > 0)
    check(H5Dwrite(impl->index.get(), H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, idx.data()),
          "cannot write the index column", fname, impl->path("index"));
  impl->status = create_dataset(fid, impl->path("status"), H5T_STD_I8LE, H5T_NATIVE_INT8, layout(&zero8),
                                {"1", "0 not run, 1 done (the row is complete)", "", ""}, fname);
  impl->outcome = create_dataset(fid, impl->path("outcome"), H5T_STD_I32LE, H5T_NATIVE_INT32, layout(&not_run),
                                 {"1", "outcome code; names in the attribute outcome_names (index = code)", "", ""},
                                 fname);
  set_strings_attr(impl->outcome.get(), "outcome_names", spec.outcome_names, fname, impl->path("outcome"));
  impl->failure_time =
      create_dataset(fid, impl->path("failure_time"), H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, layout(&nan),
                     {"s", "simulated time of the failure (the run length for successes)", "", ""}, fname);
  impl->crc = create_dataset(fid, impl->path("crc"), H5T_STD_I64LE, H5T_NATIVE_INT64, layout(&zero64),
                             {"1", "CRC-32 of the row's index, outcome, failure_time, params and metrics (checked on reading)", "", ""},
                             fname);
  ensure_group(fid, impl->path("params"), fname);
  for (const auto& c : spec.params) {
    impl->param_names.push_back(c.name);
    impl->params.push_back(create_dataset(fid, impl->path("params/" + c.name), H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE,
                                          layout(&nan), c.meta, fname));
  }
  ensure_group(fid, impl->path("metrics"), fname);
  for (const auto& c : spec.metrics) {
    impl->metric_names.push_back(c.name);
    impl->metrics.push_back(create_dataset(fid, impl->path("metrics/" + c.name), H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE,
                                           layout(&nan), c.meta, fname));
  }
  impl->file.flush(Durability::process_crash);
  return TrialTable(std::move(impl));
}

TrialTable TrialTable::open(H5File& file, const std::string& group) {
  init_thread();
  if (!file.is_open()) throw StorageError("file is closed", file.path());
  auto impl = std::make_unique<Impl>();
  impl->group = normalize(group, file.path());
  const std::string& fname = file.path();
  const hid_t fid = file.native_id();
  if (!file.is_group(impl->group)) throw StorageError("no trial table (group) here", fname, impl->group);
  impl->file = FileRef(fid, fname);
  impl->writable = file.writable();
  impl->index = open_dataset(fid, impl->path("index"), fname);
  const auto dims = extent(impl->index.get(), fname, impl->path("index"));
  if (dims.size() != 1) throw StorageError("index is not 1-D", fname, impl->path("index"));
  impl->n = static_cast<std::int64_t>(dims[0]);
  auto open_col = [&](const std::string& rel) {
    Hid d = open_dataset(fid, impl->path(rel), fname);
    const auto e = extent(d.get(), fname, impl->path(rel));
    if (e.size() != 1 || e[0] != dims[0])
      throw StorageError("column length differs from index (" + std::to_string(dims[0]) + " rows)", fname,
                         impl->path(rel));
    return d;
  };
  impl->status = open_col("status");
  impl->outcome = open_col("outcome");
  impl->failure_time = open_col("failure_time");
  if (file.has(impl->path("crc"))) impl->crc = open_col("crc");
  impl->outcome_names = get_strings_attr(impl->outcome.get(), "outcome_names", fname, impl->path("outcome"));
  {
    Hid dcpl = checked(H5Dget_create_plist(impl->outcome.get()), H5Pclose, "cannot inspect dataset", fname,
                       impl->path("outcome"));
    check(H5Pget_fill_value(dcpl.get(), H5T_NATIVE_INT32, &impl->not_run), "cannot read the fill value", fname,
          impl->path("outcome"));
  }
  for (const auto& name : list_children(fid, impl->path("params"), fname)) {
    impl->param_names.push_back(name);
    impl->params.push_back(open_col("params/" + name));
  }
  for (const auto& name : list_children(fid, impl->path("metrics"), fname)) {
    impl->metric_names.push_back(name);
    impl->metrics.push_back(open_col("metrics/" + name));
  }
  return TrialTable(std::move(impl));
}

std::int64_t TrialTable::n_rows() const { return impl_->n; }
const std::string& TrialTable::group() const { return impl_->group; }
const std::vector<std::string>& TrialTable::param_names() const { return impl_->param_names; }
const std::vector<std::string>& TrialTable::metric_names() const { return impl_->metric_names; }
const std::vector<std::string>& TrialTable::outcome_names() const { return impl_->outcome_names; }
std::int32_t TrialTable::not_run_outcome() const { return impl_->not_run; }

std::size_t TrialTable::param_column(const std::string& name) const {
  const auto& v = impl_->param_names;
  const auto it = std::find(v.begin(), v.end(), name);
  if (it == v.end()) throw StorageError("no params column '" + name + "'", impl_->fname(), impl_->group);
  return static_cast<std::size_t>(it - v.begin());
}

std::size_t TrialTable::metric_column(const std::string& name) const {
  const auto& v = impl_->metric_names;
  const auto it = std::find(v.begin(), v.end(), name);
  if (it == v.end()) throw StorageError("no metrics column '" + name + "'", impl_->fname(), impl_->group);
  return static_cast<std::size_t>(it - v.begin());
}

void TrialTable::write_rows(const std::vector<TrialRow>& rows, Durability durability) {
  init_thread();
  Impl& t = *impl_;
  t.require_writable();
  if (rows.empty()) return;
  const std::string& fname = t.fname();
  const std::size_t np = t.params.size(), nm = t.metrics.size(), m = rows.size();

  // Validate everything before writing anything.
  std::vector<std::size_t> order(m);
  std::iota(order.begin(), order.end(), std::size_t{0});
  for (const auto& r : rows) {
    if (r.index < 0 || r.index >= t.n)
      throw StorageError("row index " + std::to_string(r.index) + " outside 0.." + std::to_string(t.n - 1), fname,
                         t.group);
    if (r.params.size() != np || r.metrics.size() != nm)
      throw StorageError("row " + std::to_string(r.index) + " has " + std::to_string(r.params.size()) + " params and " +
                             std::to_string(r.metrics.size()) + " metrics, the table " + std::to_string(np) +
                             " and " + std::to_string(nm),
                         fname, t.group);
  }
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return rows[a].index < rows[b].index; });
  for (std::size_t k = 1; k < m; ++k)
    if (rows[order[k]].index == rows[order[k - 1]].index)
      throw StorageError("row " + std::to_string(rows[order[k]].index) + " appears twice in one write", fname, t.group);

  // One file selection for all columns (they have the same shape): runs of consecutive
  // indices as a union of hyperslabs, or a point list when the rows are scattered.
  Hid fspace = checked(H5Dget_space(t.status.get()), H5Sclose, "cannot read dataset shape", fname, t.group);
  std::vector<std::pair<hsize_t, hsize_t>> runs;  // (start, count)
  for (std::size_t k = 0; k < m; ++k) {
    const auto i = static_cast<hsize_t>(rows[order[k]].index);
    if (!runs.empty() && runs.back().first + runs.back().second == i)
      ++runs.back().second;
    else
      runs.emplace_back(i, 1);
  }
  if (runs.size() <= 64) {
    bool first = true;
    for (const auto& [start, count] : runs) {
      check(H5Sselect_hyperslab(fspace.get(), first ? H5S_SELECT_SET : H5S_SELECT_OR, &start, nullptr, &count,
                                nullptr),
            "cannot select rows", fname, t.group);
      first = false;
    }
  } else {
    std::vector<hsize_t> coords(m);
    for (std::size_t k = 0; k < m; ++k) coords[k] = static_cast<hsize_t>(rows[order[k]].index);
    check(H5Sselect_elements(fspace.get(), H5S_SELECT_SET, m, coords.data()), "cannot select rows", fname, t.group);
  }
  const hsize_t mdim = m;
  Hid mspace = checked(H5Screate_simple(1, &mdim, nullptr), H5Sclose, "cannot create dataspace", fname, t.group);

  std::vector<double> buf(m);
  auto write_double = [&](const Hid& d, const std::string& rel, auto&& get) {
    for (std::size_t k = 0; k < m; ++k) buf[k] = get(rows[order[k]]);
    check(H5Dwrite(d.get(), H5T_NATIVE_DOUBLE, mspace.get(), fspace.get(), H5P_DEFAULT, buf.data()),
          "cannot write rows", fname, t.path(rel));
  };
  for (std::size_t c = 0; c < np; ++c)
    write_double(t.params[c], "params/" + t.param_names[c], [c](const TrialRow& r) { return r.params[c]; });
  for (std::size_t c = 0; c < nm; ++c)
    write_double(t.metrics[c], "metrics/" + t.metric_names[c], [c](const TrialRow& r) { return r.metrics[c]; });
  write_double(t.failure_time, "failure_time", [](const TrialRow& r) { return r.failure_time; });
  {
    std::vector<std::int32_t> out(m);
    for (std::size_t k = 0; k < m; ++k) out[k] = rows[order[k]].outcome;
    check(H5Dwrite(t.outcome.get(), H5T_NATIVE_INT32, mspace.get(), fspace.get(), H5P_DEFAULT, out.data()),
          "cannot write rows", fname, t.path("outcome"));
  }
  if (t.crc.valid()) {
    std::vector<std::int64_t> crcs(m);
    for (std::size_t k = 0; k < m; ++k) crcs[k] = row_crc(rows[order[k]]);
    check(H5Dwrite(t.crc.get(), H5T_NATIVE_INT64, mspace.get(), fspace.get(), H5P_DEFAULT, crcs.data()), "cannot write rows",
          fname, t.path("crc"));
  }
  // Commit point: data first, then the status that says the rows are complete.
  t.file.flush(durability);
  const std::vector<std::int8_t> done(m, 1);
  check(H5Dwrite(t.status.get(), H5T_NATIVE_INT8, mspace.get(), fspace.get(), H5P_DEFAULT, done.data()),
        "cannot write status", fname, t.path("status"));
  t.file.flush(durability);
}

void TrialTable::write_param_column(const std::string& name, const std::vector<double>& values) {
  init_thread();
  impl_->require_writable();
  const std::size_t c = param_column(name);
  if (static_cast<std::int64_t>(values.size()) != impl_->n)
    throw StorageError("column '" + name + "' needs " + std::to_string(impl_->n) + " values, got " +
                           std::to_string(values.size()),
                       impl_->fname(), impl_->group);
  if (!values.empty())
    check(H5Dwrite(impl_->params[c].get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()),
          "cannot write column", impl_->fname(), impl_->path("params/" + name));
  impl_->file.flush(Durability::process_crash);
}

std::vector<std::uint8_t> TrialTable::status() const {
  const auto raw = impl_->read_column<std::int8_t>(impl_->status, "status");
  return std::vector<std::uint8_t>(raw.begin(), raw.end());
}

bool TrialTable::has_checksums() const { return impl_->crc.valid(); }

std::vector<std::int64_t> TrialTable::damaged_rows() const {
  const Impl& t = *impl_;
  const auto st = t.read_column<std::int8_t>(t.status, "status");
  std::vector<std::int64_t> bad;
  if (!t.crc.valid()) {
    for (std::int64_t i = 0; i < t.n; ++i)
      if (st[i] != 0 && st[i] != 1) bad.push_back(i);
    return bad;
  }
  const auto crc = t.read_column<std::int64_t>(t.crc, "crc");
  const auto index = read_index();
  const auto outcome = read_outcome();
  const auto ft = read_failure_time();
  std::vector<std::vector<double>> p, m;
  for (const auto& name : t.param_names) p.push_back(read_param(name));
  for (const auto& name : t.metric_names) m.push_back(read_metric(name));
  TrialRow r;
  for (std::int64_t i = 0; i < t.n; ++i) {
    const auto u = static_cast<std::size_t>(i);
    if (st[u] == 0) continue;  // not done: rewritten by a resume, whatever it holds
    if (st[u] != 1) {
      bad.push_back(i);
      continue;
    }
    r.index = index[u];
    r.outcome = outcome[u];
    r.failure_time = ft[u];
    r.params.clear();
    r.metrics.clear();
    for (const auto& col : p) r.params.push_back(col[u]);
    for (const auto& col : m) r.metrics.push_back(col[u]);
    if (r.index != i || row_crc(r) != crc[u]) bad.push_back(i);
  }
  return bad;
}

std::int64_t TrialTable::n_done() const {
  const auto s = status();
  return std::count(s.begin(), s.end(), std::uint8_t{1});
}

std::vector<std::int64_t> TrialTable::read_index() const {
  return impl_->read_column<std::int64_t>(impl_->index, "index");
}
std::vector<std::int32_t> TrialTable::read_outcome() const {
  return impl_->read_column<std::int32_t>(impl_->outcome, "outcome");
}
std::vector<double> TrialTable::read_failure_time() const {
  return impl_->read_column<double>(impl_->failure_time, "failure_time");
}
std::vector<double> TrialTable::read_param(const std::string& name) const {
  return impl_->read_column<double>(impl_->params[param_column(name)], "params/" + name);
}
std::vector<double> TrialTable::read_metric(const std::string& name) const {
  return impl_->read_column<double>(impl_->metrics[metric_column(name)], "metrics/" + name);
}

TrialRow TrialTable::read_row(std::int64_t index) const {
  init_thread();
  const Impl& t = *impl_;
  if (index < 0 || index >= t.n)
    throw StorageError("row index " + std::to_string(index) + " outside the table", t.fname(), t.group);
  TrialRow r;
  r.index = index;
  r.outcome = read_one<std::int32_t>(t.outcome.get(), index, t.fname(), t.path("outcome"));
  r.failure_time = read_one<double>(t.failure_time.get(), index, t.fname(), t.path("failure_time"));
  for (std::size_t c = 0; c < t.params.size(); ++c)
    r.params.push_back(read_one<double>(t.params[c].get(), index, t.fname(), t.path("params/" + t.param_names[c])));
  for (std::size_t c = 0; c < t.metrics.size(); ++c)
    r.metrics.push_back(
        read_one<double>(t.metrics[c].get(), index, t.fname(), t.path("metrics/" + t.metric_names[c])));
  return r;
}

MergeReport TrialTable::merge_from(const TrialTable& other, Durability durability) {
  init_thread();
  Impl& t = *impl_;
  t.require_writable();
  const Impl& o = *other.impl_;
  auto fail_merge = [&](const std::string& why) {
    throw StorageError("cannot merge " + o.fname() + ":" + o.group + ": " + why, t.fname(), t.group);
  };
  if (o.n != t.n) fail_merge("it has " + std::to_string(o.n) + " rows, this table " + std::to_string(t.n));
  if (o.outcome_names != t.outcome_names) fail_merge("different outcome_names");
  auto same_set = [](std::vector<std::string> a, std::vector<std::string> b) {
    std::sort(a.begin(), a.end());
    std::sort(b.begin(), b.end());
    return a == b;
  };
  if (!same_set(o.param_names, t.param_names)) fail_merge("different params columns");
  if (!same_set(o.metric_names, t.metric_names)) fail_merge("different metrics columns");

  // Whole columns of both tables, in this table's column order.
  const auto st_this = status(), st_other = other.status();
  std::vector<std::vector<double>> p_this, p_other, m_this, m_other;
  for (const auto& name : t.param_names) {
    p_this.push_back(read_param(name));
    p_other.push_back(other.read_param(name));
  }
  for (const auto& name : t.metric_names) {
    m_this.push_back(read_metric(name));
    m_other.push_back(other.read_metric(name));
  }
  const auto out_this = read_outcome(), out_other = other.read_outcome();
  const auto ft_this = read_failure_time(), ft_other = other.read_failure_time();

  MergeReport report;
  std::vector<TrialRow> batch;
  auto flush_batch = [&] {
    if (batch.empty()) return;
    write_rows(batch, durability);
    batch.clear();
  };
  for (std::int64_t i = 0; i < t.n; ++i) {
    const auto u = static_cast<std::size_t>(i);
    if (st_other[u] != 1) continue;
    if (st_this[u] == 1) {
      bool same = out_this[u] == out_other[u] && same_bits(ft_this[u], ft_other[u]);
      for (std::size_t c = 0; same && c < p_this.size(); ++c) same = same_bits(p_this[c][u], p_other[c][u]);
      for (std::size_t c = 0; same && c < m_this.size(); ++c) same = same_bits(m_this[c][u], m_other[c][u]);
      if (same)
        ++report.identical;
      else
        report.conflicting.push_back(i);
      continue;
    }
    TrialRow r;
    r.index = i;
    r.outcome = out_other[u];
    r.failure_time = ft_other[u];
    for (const auto& col : p_other) r.params.push_back(col[u]);
    for (const auto& col : m_other) r.metrics.push_back(col[u]);
    batch.push_back(std::move(r));
    ++report.copied;
    if (batch.size() == 4096) flush_batch();
  }
  flush_batch();
  return report;
}

}  // namespace uamc::storage
