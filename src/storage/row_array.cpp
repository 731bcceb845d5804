#include "storage/row_array.h"

#include <limits>

#include "storage/hdf5_detail.h"

namespace uamc::storage {

using namespace detail;

struct RowArray::Impl {
  std::string file_name, path;
  Hid dset;
  std::vector<hsize_t> dims;
  std::uint64_t row_size = 1;
};

RowArray::RowArray(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
RowArray::RowArray(RowArray&&) noexcept = default;
RowArray& RowArray::operator=(RowArray&&) noexcept = default;
RowArray::~RowArray() = default;

RowArray RowArray::create(H5File& file, const std::string& path, std::uint64_t n_rows, const Dims& row_shape,
                          const DatasetMeta& meta) {
  init_thread();
  auto impl = std::make_unique<Impl>();
  impl->file_name = file.path();
  impl->path = path;
  impl->dims.push_back(n_rows);
  for (auto d : row_shape) {
    impl->dims.push_back(d);
    impl->row_size *= d;
  }
  DatasetLayout layout;
  layout.dims = impl->dims;
  layout.chunk = impl->dims;
  layout.chunk[0] = 1;
  layout.compress = true;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  layout.fill = &nan;
  impl->dset = create_dataset(static_cast<hid_t>(file.native_id()), path, file_type<double>(), mem_type<double>(),
                              layout, meta, file.path());
  return RowArray(std::move(impl));
}

RowArray RowArray::open(H5File& file, const std::string& path) {
  init_thread();
  auto impl = std::make_unique<Impl>();
  impl->file_name = file.path();
  impl->path = path;
  impl->dset = open_dataset(static_cast<hid_t>(file.native_id()), path, file.path());
  impl->dims = extent(impl->dset.get(), file.path(), path);
  for (std::size_t k = 1; k < impl->dims.size(); ++k) impl->row_size *= impl->dims[k];
  return RowArray(std::move(impl));
}

std::uint64_t RowArray::n_rows() const { return impl_->dims.empty() ? 0 : impl_->dims[0]; }
std::uint64_t RowArray::row_size() const { return impl_->row_size; }

void RowArray::write_row(std::uint64_t i, const double* data) {
  init_thread();
  std::vector<hsize_t> start(impl_->dims.size(), 0), count = impl_->dims;
  start[0] = i;
  count[0] = 1;
  Hid space = checked(H5Dget_space(impl_->dset.get()), H5Sclose, "H5Dget_space", impl_->file_name, impl_->path);
  check(H5Sselect_hyperslab(space.get(), H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr),
        "H5Sselect_hyperslab", impl_->file_name, impl_->path);
  Hid mem = checked(H5Screate_simple(static_cast<int>(count.size()), count.data(), nullptr), H5Sclose,
                    "H5Screate_simple", impl_->file_name, impl_->path);
  check(H5Dwrite(impl_->dset.get(), H5T_NATIVE_DOUBLE, mem.get(), space.get(), H5P_DEFAULT, data), "H5Dwrite",
        impl_->file_name, impl_->path);
}

}  // namespace uamc::storage
