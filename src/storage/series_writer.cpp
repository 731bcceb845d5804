#include "storage/series_writer.h"

#include <algorithm>
#include <set>

#include "storage/hdf5_detail.h"

namespace uamc::storage {

using namespace detail;

struct SeriesWriter::Impl {
  struct Signal {
    std::string name, path;
    std::size_t width = 1, offset = 0;
    Hid dset;
  };
  FileRef file;
  std::vector<Signal> signals;
  std::vector<double> scratch;  // one signal's block, de-interleaved
};

SeriesWriter::SeriesWriter(H5File& file, const std::string& group, std::vector<SignalSpec> signals,
                           std::size_t block_rows, int deflate_level)
    : impl_(std::make_unique<Impl>()), block_rows_(block_rows) {
  init_thread();
  if (!file.is_open()) throw StorageError("file is closed", file.path());
  const std::string g = normalize(group, file.path());
  if (signals.empty()) throw StorageError("a series needs at least one signal", file.path(), g);
  if (block_rows == 0) throw StorageError("block_rows must be positive", file.path(), g);
  impl_->file = FileRef(file.native_id(), file.path());
  ensure_group(file.native_id(), g, file.path());
  std::set<std::string> seen;
  std::size_t max_width = 0;
  for (auto& s : signals) {
    if (s.width == 0) throw StorageError("signal '" + s.name + "' has width 0", file.path(), g);
    if (s.name.empty() || !seen.insert(s.name).second)
      throw StorageError("signal names must be unique and non-empty: '" + s.name + "'", file.path(), g);
    Impl::Signal sig;
    sig.name = s.name;
    sig.path = join(g, s.name);
    sig.width = s.width;
    sig.offset = width_;
    DatasetLayout layout;
    if (s.width == 1) {
      layout.dims = {0};
      layout.maxdims = {H5S_UNLIMITED};
      layout.chunk = {block_rows};
    } else {
      layout.dims = {0, s.width};
      layout.maxdims = {H5S_UNLIMITED, s.width};
      layout.chunk = {block_rows, s.width};
    }
    layout.compress = true;
    layout.deflate_level = deflate_level;
    // Each chunk is written whole, once: compress and write it at once instead of keeping
    // up to 1 MiB of chunks per signal in HDF5's chunk cache until finish().
    layout.no_chunk_cache = true;
    sig.dset = create_dataset(file.native_id(), sig.path, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, layout, s.meta,
                              file.path());
    width_ += s.width;
    max_width = std::max(max_width, s.width);
    impl_->signals.push_back(std::move(sig));
  }
  buffer_.assign(block_rows_ * width_, 0.0);
  impl_->scratch.assign(block_rows_ * max_width, 0.0);
}

SeriesWriter::SeriesWriter(SeriesWriter&&) noexcept = default;
SeriesWriter& SeriesWriter::operator=(SeriesWriter&&) noexcept = default;

SeriesWriter::~SeriesWriter() {
  if (impl_ && !buffer_.empty()) {
    try {
      finish();
    } catch (...) {
      // Destructors do not throw; call finish() to see write errors.
    }
  }
}

std::size_t SeriesWriter::n_signals() const { return impl_->signals.size(); }

std::size_t SeriesWriter::offset(std::size_t signal) const { return impl_->signals.at(signal).offset; }

std::size_t SeriesWriter::offset(const std::string& name) const {
  for (const auto& s : impl_->signals)
    if (s.name == name) return s.offset;
  throw StorageError("no signal '" + name + "'", impl_->file.path());
}

void SeriesWriter::throw_finished() const {
  throw StorageError("append after finish()", impl_ ? impl_->file.path() : std::string());
}

void SeriesWriter::write_block() {
  if (buffered_ == 0) return;
  init_thread();
  const std::string& file = impl_->file.path();
  const hsize_t n0 = written_, m = buffered_;
  for (auto& s : impl_->signals) {
    // De-interleave this signal's columns into a contiguous (m, k) block.
    double* out = impl_->scratch.data();
    const double* in = buffer_.data() + s.offset;
    for (std::size_t r = 0; r < m; ++r, in += width_, out += s.width)
      std::copy(in, in + s.width, out);
    const int rank = s.width == 1 ? 1 : 2;
    const hsize_t new_dims[2] = {n0 + m, s.width};
    check(H5Dset_extent(s.dset.get(), new_dims), "cannot extend dataset", file, s.path);
    Hid fspace = checked(H5Dget_space(s.dset.get()), H5Sclose, "cannot read dataset shape", file, s.path);
    const hsize_t start[2] = {n0, 0}, count[2] = {m, s.width};
    check(H5Sselect_hyperslab(fspace.get(), H5S_SELECT_SET, start, nullptr, count, nullptr),
          "cannot select rows", file, s.path);
    Hid mspace = checked(H5Screate_simple(rank, count, nullptr), H5Sclose, "cannot create dataspace", file, s.path);
    check(H5Dwrite(s.dset.get(), H5T_NATIVE_DOUBLE, mspace.get(), fspace.get(), H5P_DEFAULT, impl_->scratch.data()),
          "cannot write samples", file, s.path);
  }
  written_ += buffered_;
  buffered_ = 0;
}

void SeriesWriter::finish() {
  if (buffer_.empty()) return;
  write_block();
  buffer_.clear();
  buffer_.shrink_to_fit();
  for (auto& s : impl_->signals) s.dset.reset();
}

}  // namespace uamc::storage
