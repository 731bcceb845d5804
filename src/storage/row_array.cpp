#include "storage/row_array.h"

#include <limits>

#include "storage/hdf5_detail.h"

namespace uamc::storage {

using namespace detail;

struct RowArray::Impl {
  FileRef file;
  bool writable = false;
  std::string path;
  Hid dset;
  std::vector<hsize_t> dims;
  std::uint64_t row_size = 1;

  const std::string& fname() const { return file.path(); }

  // File selection of row i and the matching memory space.
  std::pair<Hid, Hid> select_row(std::uint64_t i) const {
    if (i >= dims[0])
      throw StorageError("row " + std::to_string(i) + " outside 0.." + std::to_string(dims[0]) + "-1", fname(), path);
    std::vector<hsize_t> start(dims.size(), 0), count = dims;
    start[0] = i;
    count[0] = 1;
    Hid space = checked(H5Dget_space(dset.get()), H5Sclose, "cannot read dataset shape", fname(), path);
    check(H5Sselect_hyperslab(space.get(), H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr),
          "cannot select row", fname(), path);
    Hid mem = checked(H5Screate_simple(static_cast<int>(count.size()), count.data(), nullptr), H5Sclose,
                      "cannot create dataspace", fname(), path);
    return {std::move(space), std::move(mem)};
  }
};

RowArray::RowArray(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
RowArray::RowArray(RowArray&&) noexcept = default;
RowArray& RowArray::operator=(RowArray&&) noexcept = default;
RowArray::~RowArray() = default;

RowArray RowArray::create(H5File& file, const std::string& path, std::uint64_t n_rows, const Dims& row_shape,
                          const DatasetMeta& meta, bool compress) {
  init_thread();
  if (!file.is_open() || !file.writable()) throw StorageError("file is not open for writing", file.path());
  auto impl = std::make_unique<Impl>();
  impl->file = FileRef(file.native_id(), file.path());
  impl->writable = true;
  impl->path = normalize(path, file.path());
  impl->dims.push_back(n_rows);
  for (auto d : row_shape) {
    if (d == 0) throw StorageError("a row dimension is 0", file.path(), impl->path);
    impl->dims.push_back(d);
    impl->row_size *= d;
  }
  DatasetLayout layout;
  layout.dims = impl->dims;
  layout.chunk = impl->dims;
  layout.chunk[0] = 1;
  layout.compress = compress;
  layout.alloc_early = !compress;  // every chunk exists from the start: row writes change no metadata
  const double nan = std::numeric_limits<double>::quiet_NaN();
  layout.fill = &nan;
  impl->dset = create_dataset(file.native_id(), impl->path, file_type<double>(), mem_type<double>(), layout, meta,
                              file.path());
  return RowArray(std::move(impl));
}

RowArray RowArray::open(H5File& file, const std::string& path) {
  init_thread();
  if (!file.is_open()) throw StorageError("file is closed", file.path());
  auto impl = std::make_unique<Impl>();
  impl->file = FileRef(file.native_id(), file.path());
  impl->writable = file.writable();
  impl->path = normalize(path, file.path());
  impl->dset = open_dataset(file.native_id(), impl->path, file.path());
  impl->dims = extent(impl->dset.get(), file.path(), impl->path);
  if (impl->dims.empty()) throw StorageError("a scalar is not a row array", file.path(), impl->path);
  for (std::size_t k = 1; k < impl->dims.size(); ++k) impl->row_size *= impl->dims[k];
  return RowArray(std::move(impl));
}

std::uint64_t RowArray::n_rows() const { return impl_->dims[0]; }
std::uint64_t RowArray::row_size() const { return impl_->row_size; }
Dims RowArray::row_shape() const { return Dims(impl_->dims.begin() + 1, impl_->dims.end()); }

void RowArray::write_row(std::uint64_t i, const double* data) {
  init_thread();
  if (!impl_->writable) throw StorageError("the array's file is open read-only", impl_->fname(), impl_->path);
  if (data == nullptr) throw StorageError("null row data", impl_->fname(), impl_->path);
  const auto [space, mem] = impl_->select_row(i);
  check(H5Dwrite(impl_->dset.get(), H5T_NATIVE_DOUBLE, mem.get(), space.get(), H5P_DEFAULT, data), "cannot write row",
        impl_->fname(), impl_->path);
}

std::vector<double> RowArray::read_row(std::uint64_t i) const {
  init_thread();
  const auto [space, mem] = impl_->select_row(i);
  std::vector<double> out(impl_->row_size);
  check(H5Dread(impl_->dset.get(), H5T_NATIVE_DOUBLE, mem.get(), space.get(), H5P_DEFAULT, out.data()),
        "cannot read row", impl_->fname(), impl_->path);
  return out;
}

}  // namespace uamc::storage
