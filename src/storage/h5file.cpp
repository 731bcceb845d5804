// H5File: every operation of the HDF5 C API that uamc uses, each wrapped with the file and
// object named in its error. Past 500 lines because it is that one wrapper: splitting it
// would spread the shared error and handle plumbing (hdf5_detail.h) over several files.
#include "storage/h5file.h"

#include <cstring>
#include <filesystem>
#include <system_error>

#include "storage/checksum.h"
#include "storage/hdf5_detail.h"

namespace uamc::storage {

using namespace detail;

StorageError::StorageError(const std::string& message, std::string file, std::string object, std::string chain)
    : std::runtime_error((file.empty() ? std::string() : file + ": ") +
                         (object.empty() ? std::string() : "'" + object + "': ") + message),
      file_(std::move(file)),
      object_(std::move(object)),
      chain_(std::move(chain)) {}

namespace {

// File-access properties of every file: lock the file (one writer, or readers), but do not
// fail on file systems without lock support (some NFS and Lustre mounts), where HDF5 1.10
// would otherwise refuse to open anything. HDF5_USE_FILE_LOCKING still overrides this.
Hid base_fapl(const std::string& path) {
  Hid fapl = checked(H5Pcreate(H5P_FILE_ACCESS), H5Pclose, "cannot create a property list", path, "");
  check(H5Pset_file_locking(fapl.get(), 1, 1), "cannot configure file locking", path, "");
  return fapl;
}

// File-access properties of every writable file.
//
// Metadata cache: automatic resizing off and evictions disabled, so that HDF5 writes dirty
// metadata (object headers, B-tree nodes, heaps, the superblock's end-of-allocation) only
// when the file is flushed or closed, never in between because the cache ran out of room.
// If the process is killed, the metadata on disk is therefore exactly what the last
// completed flush wrote (not a mix of old and newer entries that could reference each other
// inconsistently). Raw data written after the flush may or may not be on disk, which the
// tables of this layer handle with their own commit order (see trial_table.h). The cost is
// memory: the cache grows with the metadata dirtied between two flushes, which for this
// program's files (tens of datasets, flushed at every table write) stays in the megabytes.
// What it does not do: make a flush atomic. A kill in the middle of a flush that writes
// dirty metadata can leave part of it written; the tables avoid having any dirty metadata
// when they flush rows (trial_table.h). Test: "Writable files write no metadata to disk
// between flushes".
Hid writable_fapl(const std::string& path) {
  Hid fapl = base_fapl(path);
  H5AC_cache_config_t cfg;
  cfg.version = H5AC__CURR_CACHE_CONFIG_VERSION;
  check(H5Pget_mdc_config(fapl.get(), &cfg), "cannot read the metadata cache configuration", path, "");
  constexpr std::size_t kCacheBytes = 16u << 20;
  cfg.incr_mode = H5C_incr__off;
  cfg.flash_incr_mode = H5C_flash_incr__off;
  cfg.decr_mode = H5C_decr__off;
  cfg.evictions_enabled = false;
  cfg.set_initial_size = true;
  cfg.initial_size = kCacheBytes;
  if (cfg.max_size < kCacheBytes) cfg.max_size = kCacheBytes;
  if (cfg.min_size > kCacheBytes) cfg.min_size = kCacheBytes;
  check(H5Pset_mdc_config(fapl.get(), &cfg), "cannot configure the metadata cache", path, "");
  return fapl;
}

Hid open_object(hid_t file, const std::string& obj_path, const std::string& file_name) {
  init_thread();
  return checked(H5Oopen(file, obj_path.c_str(), H5P_DEFAULT), H5Oclose, "cannot open object", file_name,
                 obj_path);
}

template <class T>
void set_numeric_attr(hid_t file, const std::string& file_name, const std::string& obj_path,
                      const std::string& name, const T* values, std::size_t n, bool scalar) {
  const std::string p = normalize(obj_path, file_name);
  Hid obj = open_object(file, p, file_name);
  const htri_t e = H5Aexists(obj.get(), name.c_str());
  if (e < 0) fail("cannot look up attribute '" + name + "'", file_name, p);
  if (e > 0) {
    // Same type and shape: overwrite the value in place. The object header keeps its size,
    // so nothing is allocated in the file (a full disk cannot fail the next flush).
    Hid old = checked(H5Aopen(obj.get(), name.c_str(), H5P_DEFAULT), H5Aclose, ("cannot open attribute '" + name + "'").c_str(),
                      file_name, p);
    Hid type = checked(H5Aget_type(old.get()), H5Tclose, "cannot read attribute type", file_name, p);
    Hid space = checked(H5Aget_space(old.get()), H5Sclose, "cannot read attribute shape", file_name, p);
    const bool old_scalar = H5Sget_simple_extent_type(space.get()) == H5S_SCALAR;
    if (H5Tequal(type.get(), file_type<T>()) > 0 && old_scalar == scalar &&
        H5Sget_simple_extent_npoints(space.get()) == static_cast<hssize_t>(n) && n > 0) {
      check(H5Awrite(old.get(), mem_type<T>(), values), "cannot write attribute", file_name, p);
      return;
    }
    old.reset();
    check(H5Adelete(obj.get(), name.c_str()), "cannot replace attribute", file_name, p);
  }
  const hsize_t dim = n;
  Hid space = scalar ? checked(H5Screate(H5S_SCALAR), H5Sclose, "cannot create dataspace", file_name, p)
                     : checked(H5Screate_simple(1, &dim, nullptr), H5Sclose, "cannot create dataspace", file_name, p);
  Hid attr = checked(H5Acreate2(obj.get(), name.c_str(), file_type<T>(), space.get(), H5P_DEFAULT, H5P_DEFAULT),
                     H5Aclose, ("cannot create attribute '" + name + "'").c_str(), file_name, p);
  if (n > 0) check(H5Awrite(attr.get(), mem_type<T>(), values), "cannot write attribute", file_name, p);
}

// Reads a numeric attribute as T (class checked: integers for integer T, integers or
// floats for double).
template <class T>
std::vector<T> get_numeric_attr(hid_t file, const std::string& file_name, const std::string& obj_path,
                                const std::string& name) {
  const std::string p = normalize(obj_path, file_name);
  Hid obj = open_object(file, p, file_name);
  Hid attr = checked(H5Aopen(obj.get(), name.c_str(), H5P_DEFAULT), H5Aclose,
                     ("no attribute '" + name + "'").c_str(), file_name, p);
  Hid type = checked(H5Aget_type(attr.get()), H5Tclose, "cannot read attribute type", file_name, p);
  const H5T_class_t cls = H5Tget_class(type.get());
  const bool ok = cls == H5T_INTEGER || (std::is_floating_point_v<T> && cls == H5T_FLOAT);
  if (!ok)
    throw StorageError("attribute '" + name + "' is not " +
                           (std::is_floating_point_v<T> ? "numeric" : "an integer"),
                       file_name, p);
  Hid space = checked(H5Aget_space(attr.get()), H5Sclose, "cannot read attribute shape", file_name, p);
  const hssize_t n = H5Sget_simple_extent_npoints(space.get());
  if (n < 0) fail("cannot read attribute shape", file_name, p);
  std::vector<T> out(static_cast<std::size_t>(n));
  if (n > 0)
    check(H5Aread(attr.get(), mem_type<T>(), out.data()), ("cannot read attribute '" + name + "'").c_str(),
          file_name, p);
  return out;
}

template <class T>
T single(std::vector<T> v, const std::string& file_name, const std::string& obj_path, const std::string& name) {
  if (v.size() != 1)
    throw StorageError("attribute '" + name + "' has " + std::to_string(v.size()) + " values, expected 1",
                       file_name, obj_path);
  return std::move(v[0]);
}

herr_t collect_attr_name(hid_t, const char* name, const H5A_info_t*, void* client) {
  static_cast<std::vector<std::string>*>(client)->emplace_back(name);
  return 0;
}

// A flush writes the superblock, which holds the file's end-of-allocation (EOA), last: HDF5
// flushes raw data, then the metadata cache ring by ring, the superblock's ring at the end. A
// kill inside a flush that allocated file space (an append's new chunk) can therefore leave
// the chunk and the metadata pointing at it on disk, past the EOA the old superblock still
// holds; every later access to that chunk fails with "addr overflow ... eoa" (the
// AppendTable crash-test flake). Nothing that was committed lies there (a row is committed by
// a later flush, which wrote the superblock), but the next append rewrites that chunk. So a
// file opened for writing whose size exceeds its EOA gets the EOA moved to its end
// (H5Fincrement_filesize(0): EOA = max(EOA, EOF), what `h5clear --increment=0` does): the
// space of the interrupted flush is then allocated (at worst unused), and new allocations go
// after it. A cleanly closed file has EOF == EOA (HDF5 truncates to the EOA): no change.
// Readers are safe without it: the tables read committed rows only (append_table.h).
void cover_interrupted_allocation(hid_t id, const std::string& path) {
  haddr_t eoa = 0;
  check(H5Fget_eoa(id, &eoa), "cannot read the end of allocation", path, "");
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  if (!ec && size > eoa) check(H5Fincrement_filesize(id, 0), "cannot extend the end of allocation", path, "");
}

}  // namespace

// ------------------------------------------------------------------------------- lifecycle

H5File::H5File(std::int64_t id, std::string path, bool writable)
    : id_(id), path_(std::move(path)), writable_(writable) {}

H5File H5File::create(const std::string& path, bool overwrite) {
  init_thread();
  std::error_code ec;
  if (!overwrite && std::filesystem::exists(path, ec))
    throw StorageError("file exists (refusing to overwrite it)", path);
  Hid fapl = writable_fapl(path);
  // The root group tracks link creation order like every group of this layer.
  Hid fcpl = checked(H5Pcreate(H5P_FILE_CREATE), H5Pclose, "cannot create a property list", path, "");
  check(H5Pset_link_creation_order(fcpl.get(), H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED),
        "cannot set link creation order", path, "");
  check(H5Pset_obj_track_times(fcpl.get(), 0), "cannot disable time tracking", path, "");
  const hid_t id = H5Fcreate(path.c_str(), overwrite ? H5F_ACC_TRUNC : H5F_ACC_EXCL, fcpl.get(), fapl.get());
  if (id < 0) fail("cannot create the file", path, "");
  return H5File(id, path, true);
}

H5File H5File::open_rw(const std::string& path) {
  init_thread();
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw StorageError("no such file", path);
  Hid fapl = writable_fapl(path);
  const hid_t id = H5Fopen(path.c_str(), H5F_ACC_RDWR, fapl.get());
  if (id < 0) fail("cannot open the file for writing", path, "");
  H5File file(id, path, true);
  cover_interrupted_allocation(id, path);
  return file;
}

H5File H5File::open_ro(const std::string& path) {
  init_thread();
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw StorageError("no such file", path);
  Hid fapl = base_fapl(path);
  const hid_t id = H5Fopen(path.c_str(), H5F_ACC_RDONLY, fapl.get());
  if (id < 0) fail("cannot open the file", path, "");
  return H5File(id, path, false);
}

H5File::H5File(H5File&& o) noexcept
    : id_(std::exchange(o.id_, -1)), path_(std::move(o.path_)), writable_(o.writable_) {}

H5File& H5File::operator=(H5File&& o) noexcept {
  if (this != &o) {
    release_file(id_);
    id_ = std::exchange(o.id_, -1);
    path_ = std::move(o.path_);
    writable_ = o.writable_;
  }
  return *this;
}

H5File::~H5File() { release_file(id_); }

void H5File::flush(Durability durability) {
  if (id_ < 0) throw StorageError("file is closed", path_);
  flush_file(id_, path_, durability);
}

void H5File::close() {
  if (id_ < 0) return;
  init_thread();
  const hid_t id = std::exchange(id_, -1);
  // Flush first: while another object (a dataset of a SeriesWriter, a table) holds the file,
  // H5Fclose only drops this handle and returns success, and the data would be written, its
  // errors unseen, when the last object closes. A flush reports them here.
  try {
    flush_file(id, path_, Durability::process_crash);
  } catch (...) {
    release_file(id);
    throw;
  }
  check(H5Fclose(id), "cannot close the file", path_, "");
}

void skip_library_cleanup_at_exit() {
  // HDF5 1.10 crashes in its exit handler (H5F__close_cb) on a file whose close failed (a
  // full disk): it is left half closed in the library's table. Every file of this program
  // is closed by its owner; nothing is lost by not cleaning up at exit.
  H5dont_atexit();
}

// ------------------------------------------------------------------------------- structure

bool H5File::has(const std::string& obj_path) const { return exists(id_, normalize(obj_path, path_)); }

namespace {
H5O_type_t object_type(hid_t file, const std::string& p) {
  if (!exists(file, p)) return H5O_TYPE_UNKNOWN;
  H5O_info_t info;
  if (H5Oget_info_by_name(file, p.c_str(), &info, H5P_DEFAULT) < 0) {
    H5Eclear2(H5E_DEFAULT);
    return H5O_TYPE_UNKNOWN;
  }
  return info.type;
}
}  // namespace

bool H5File::is_group(const std::string& obj_path) const {
  return object_type(id_, normalize(obj_path, path_)) == H5O_TYPE_GROUP;
}

bool H5File::is_dataset(const std::string& obj_path) const {
  return object_type(id_, normalize(obj_path, path_)) == H5O_TYPE_DATASET;
}

void H5File::create_group(const std::string& group_path) {
  init_thread();
  ensure_group(id_, normalize(group_path, path_), path_);
}

std::vector<std::string> H5File::list(const std::string& group_path) const {
  init_thread();
  return list_children(id_, normalize(group_path, path_), path_);
}

void H5File::remove(const std::string& obj_path) {
  init_thread();
  const std::string p = normalize(obj_path, path_);
  check(H5Ldelete(id_, p.c_str(), H5P_DEFAULT), "cannot remove", path_, p);
}

// ------------------------------------------------------------------------------ attributes

void H5File::set_attr(const std::string& obj_path, const std::string& name, const std::string& value) {
  const std::string p = normalize(obj_path, path_);
  Hid obj = open_object(id_, p, path_);
  set_string_attr(obj.get(), name, value, path_, p);
}

void H5File::set_attr(const std::string& obj_path, const std::string& name, const char* value) {
  set_attr(obj_path, name, std::string(value));
}

void H5File::set_attr(const std::string& obj_path, const std::string& name, double value) {
  set_numeric_attr(id_, path_, obj_path, name, &value, 1, true);
}
void H5File::set_attr(const std::string& obj_path, const std::string& name, std::int64_t value) {
  set_numeric_attr(id_, path_, obj_path, name, &value, 1, true);
}
void H5File::set_attr(const std::string& obj_path, const std::string& name, std::int32_t value) {
  set_numeric_attr(id_, path_, obj_path, name, &value, 1, true);
}
void H5File::set_attr(const std::string& obj_path, const std::string& name, std::int8_t value) {
  set_numeric_attr(id_, path_, obj_path, name, &value, 1, true);
}
void H5File::set_attr(const std::string& obj_path, const std::string& name, const std::vector<double>& values) {
  set_numeric_attr(id_, path_, obj_path, name, values.data(), values.size(), false);
}
void H5File::set_attr(const std::string& obj_path, const std::string& name,
                      const std::vector<std::int64_t>& values) {
  set_numeric_attr(id_, path_, obj_path, name, values.data(), values.size(), false);
}

void H5File::set_attr(const std::string& obj_path, const std::string& name,
                      const std::vector<std::string>& values) {
  const std::string p = normalize(obj_path, path_);
  Hid obj = open_object(id_, p, path_);
  set_strings_attr(obj.get(), name, values, path_, p);
}

bool H5File::has_attr(const std::string& obj_path, const std::string& name) const {
  const std::string p = normalize(obj_path, path_);
  Hid obj = open_object(id_, p, path_);
  const htri_t e = H5Aexists(obj.get(), name.c_str());
  if (e < 0) fail("cannot look up attribute '" + name + "'", path_, p);
  return e > 0;
}

std::vector<std::string> H5File::attr_names(const std::string& obj_path) const {
  const std::string p = normalize(obj_path, path_);
  Hid obj = open_object(id_, p, path_);
  std::vector<std::string> names;
  hsize_t idx = 0;
  check(H5Aiterate2(obj.get(), H5_INDEX_NAME, H5_ITER_INC, &idx, collect_attr_name, &names),
        "cannot list attributes", path_, p);
  return names;
}

std::string H5File::get_attr_string(const std::string& obj_path, const std::string& name) const {
  const std::string p = normalize(obj_path, path_);
  Hid obj = open_object(id_, p, path_);
  return single(get_strings_attr(obj.get(), name, path_, p), path_, p, name);
}

std::vector<std::string> H5File::get_attr_strings(const std::string& obj_path, const std::string& name) const {
  const std::string p = normalize(obj_path, path_);
  Hid obj = open_object(id_, p, path_);
  return get_strings_attr(obj.get(), name, path_, p);
}

double H5File::get_attr_double(const std::string& obj_path, const std::string& name) const {
  return single(get_numeric_attr<double>(id_, path_, obj_path, name), path_, obj_path, name);
}

std::int64_t H5File::get_attr_int64(const std::string& obj_path, const std::string& name) const {
  return single(get_numeric_attr<std::int64_t>(id_, path_, obj_path, name), path_, obj_path, name);
}

std::vector<double> H5File::get_attr_doubles(const std::string& obj_path, const std::string& name) const {
  return get_numeric_attr<double>(id_, path_, obj_path, name);
}

std::vector<std::int64_t> H5File::get_attr_int64s(const std::string& obj_path, const std::string& name) const {
  return get_numeric_attr<std::int64_t>(id_, path_, obj_path, name);
}

// --------------------------------------------------------------------------------- strings

void H5File::write_string(const std::string& dataset_path, const std::string& text, const DatasetMeta& meta) {
  init_thread();
  const std::string p = normalize(dataset_path, path_);
  Hid type = vl_utf8_string_type(path_);
  Hid dset = create_dataset(id_, p, type.get(), type.get(), DatasetLayout{}, meta, path_);
  const char* ptr = text.c_str();
  // A variable-length string is written through HDF5's type conversion, whose buffer is
  // 1 MiB by default, allocated zeroed at every write: 256 page faults for one pointer. One
  // element needs sizeof(hvl_t) bytes; 4 KiB is ample. (Half the fixed cost of a trace file
  // was these buffers: docs/SPEED.md, "The trace's fixed cost".)
  Hid dxpl = checked(H5Pcreate(H5P_DATASET_XFER), H5Pclose, "cannot create a property list", path_, p);
  check(H5Pset_buffer(dxpl.get(), 4096, nullptr, nullptr), "cannot set the conversion buffer", path_, p);
  check(H5Dwrite(dset.get(), type.get(), H5S_ALL, H5S_ALL, dxpl.get(), &ptr), "cannot write string", path_, p);
  set_attr(p, "crc32", static_cast<std::int64_t>(crc32(text.data(), text.size())));
}

std::string H5File::read_string(const std::string& dataset_path) const {
  const std::string p = normalize(dataset_path, path_);
  Hid dset = open_dataset(id_, p, path_);
  Hid type = checked(H5Dget_type(dset.get()), H5Tclose, "cannot read dataset type", path_, p);
  if (H5Tget_class(type.get()) != H5T_STRING) throw StorageError("not a string dataset", path_, p);
  Hid space = checked(H5Dget_space(dset.get()), H5Sclose, "cannot read dataset shape", path_, p);
  if (H5Sget_simple_extent_npoints(space.get()) != 1) throw StorageError("not a single string", path_, p);
  const htri_t is_vl = H5Tis_variable_str(type.get());
  if (is_vl < 0) fail("cannot read dataset type", path_, p);
  std::string out;
  if (is_vl) {
    char* s = nullptr;
    check(H5Dread(dset.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, &s), "cannot read string", path_, p);
    out = s ? s : "";
    H5Dvlen_reclaim(type.get(), space.get(), H5P_DEFAULT, &s);
  } else {
    const std::size_t size = H5Tget_size(type.get());
    out.assign(size, '\0');
    check(H5Dread(dset.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()), "cannot read string", path_, p);
    out.resize(strnlen(out.c_str(), size));
  }
  // Texts written by write_string carry their CRC-32 (older files and other writers: none).
  if (has_attr(p, "crc32") && get_attr_int64(p, "crc32") != static_cast<std::int64_t>(crc32(out.data(), out.size())))
    throw StorageError("the stored text is damaged: its CRC-32 checksum does not match (the file was changed after it was written)",
                       path_, p);
  return out;
}

// ---------------------------------------------------------------------------------- arrays

template <StorageScalar T>
void H5File::write_array(const std::string& dataset_path, const T* data, const Dims& dims, const DatasetMeta& meta) {
  init_thread();
  const std::string p = normalize(dataset_path, path_);
  DatasetLayout layout;
  layout.dims.assign(dims.begin(), dims.end());
  std::size_t n = 1;
  for (auto d : dims) n *= d;
  constexpr std::size_t kContiguousMax = 4096, kChunkBytes = 256 * 1024;
  if (!dims.empty() && n * sizeof(T) > kContiguousMax) {
    layout.chunk = chunk_shape(layout.dims, sizeof(T), kChunkBytes);
    layout.compress = true;
  }
  Hid dset = create_dataset(id_, p, file_type<T>(), mem_type<T>(), layout, meta, path_);
  if (n > 0) {
    if (data == nullptr) throw StorageError("null data for a non-empty array", path_, p);
    check(H5Dwrite(dset.get(), mem_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, data), "cannot write dataset", path_, p);
  }
}

template <StorageScalar T>
Array<T> H5File::read_array(const std::string& dataset_path) const {
  const std::string p = normalize(dataset_path, path_);
  Hid dset = open_dataset(id_, p, path_);
  Hid type = checked(H5Dget_type(dset.get()), H5Tclose, "cannot read dataset type", path_, p);
  const H5T_class_t cls = H5Tget_class(type.get());
  if (!(cls == H5T_INTEGER || (std::is_floating_point_v<T> && cls == H5T_FLOAT)))
    throw StorageError(std::is_floating_point_v<T> ? "not a numeric dataset" : "not an integer dataset", path_, p);
  Array<T> out;
  const auto dims = extent(dset.get(), path_, p);
  out.dims.assign(dims.begin(), dims.end());
  std::size_t n = 1;
  for (auto d : dims) n *= d;
  out.data.resize(n);
  if (n > 0)
    check(H5Dread(dset.get(), mem_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data.data()), "cannot read dataset",
          path_, p);
  return out;
}

#define UAMC_STORAGE_INSTANTIATE(T)                                                                   \
  template void H5File::write_array<T>(const std::string&, const T*, const Dims&, const DatasetMeta&); \
  template Array<T> H5File::read_array<T>(const std::string&) const;
UAMC_STORAGE_INSTANTIATE(double)
UAMC_STORAGE_INSTANTIATE(std::int64_t)
UAMC_STORAGE_INSTANTIATE(std::int32_t)
UAMC_STORAGE_INSTANTIATE(std::int8_t)
#undef UAMC_STORAGE_INSTANTIATE

void H5File::overwrite_array(const std::string& dataset_path, const std::vector<std::int64_t>& data) {
  const std::string p = normalize(dataset_path, path_);
  Hid dset = open_dataset(id_, p, path_);
  std::size_t n = 1;
  for (auto d : extent(dset.get(), path_, p)) n *= d;
  if (n != data.size())
    throw StorageError("has " + std::to_string(n) + " elements, not " + std::to_string(data.size()), path_, p);
  if (n > 0)
    check(H5Dwrite(dset.get(), H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()), "cannot write dataset", path_, p);
}

Dims H5File::dims(const std::string& dataset_path) const {
  const std::string p = normalize(dataset_path, path_);
  Hid dset = open_dataset(id_, p, path_);
  const auto d = extent(dset.get(), path_, p);
  return Dims(d.begin(), d.end());
}

DatasetMeta H5File::read_meta(const std::string& dataset_path) const {
  const std::string p = normalize(dataset_path, path_);
  Hid obj = open_object(id_, p, path_);
  DatasetMeta meta;
  auto get = [&](const char* name, std::string& out) {
    const htri_t e = H5Aexists(obj.get(), name);
    if (e < 0) fail(std::string("cannot look up attribute '") + name + "'", path_, p);
    out = e > 0 ? single(get_strings_attr(obj.get(), name, path_, p), path_, p, name) : std::string();
  };
  get("unit", meta.unit);
  get("description", meta.description);
  get("frame", meta.frame);
  get("components", meta.components);
  return meta;
}

// ------------------------------------------------------------------------------------ copy

void copy_object(const H5File& src, const std::string& src_path, H5File& dst, const std::string& dst_path) {
  init_thread();
  const std::string s = normalize(src_path, src.path());
  const std::string d = normalize(dst_path, dst.path());
  if (!src.has(s)) throw StorageError("no such object to copy", src.path(), s);
  if (d == "/" || dst.has(d)) throw StorageError("copy destination already exists", dst.path(), d);
  ensure_parent(dst.native_id(), d, dst.path());
  check(H5Ocopy(src.native_id(), s.c_str(), dst.native_id(), d.c_str(), H5P_DEFAULT, H5P_DEFAULT),
        ("cannot copy '" + s + "' from " + src.path()).c_str(), dst.path(), d);
}

}  // namespace uamc::storage
