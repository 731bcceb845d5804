#include "storage/hdf5_detail.h"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

namespace uamc::storage::detail {

// HDF5's automatic error printing is a per-thread setting of the library: asked of HDF5
// each time (two cheap calls), so this layer keeps no state of its own.
void init_thread() {
  H5open();
  H5E_auto2_t func = nullptr;
  void* data = nullptr;
  if (H5Eget_auto2(H5E_DEFAULT, &func, &data) < 0 || func != nullptr) H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
}

namespace {

struct Chain {
  std::string text;      // every frame, one per line (for --verbose)
  std::string os_error;  // the operating system's message, when a frame quotes one
  std::string innermost; // the description of the innermost frame
};

herr_t collect_error(unsigned, const H5E_error2_t* err, void* client) {
  auto* out = static_cast<Chain*>(client);
  const std::string desc = err->desc ? err->desc : "";
  char minor[128] = {0};
  const bool has_minor = H5Eget_msg(err->min_num, nullptr, minor, sizeof minor) > 0;
  out->text += std::string("  ") + (err->func_name ? err->func_name : "?") + "(): " + desc +
               (has_minor ? std::string(" (") + minor + ")" : std::string()) + "\n";
  // HDF5's file drivers quote strerror: "..., errno = 28, error message = 'No space left on device', ...".
  const std::size_t m = desc.find("error message = '");
  if (m != std::string::npos && out->os_error.empty()) {
    const std::size_t b = m + 17, e = desc.find('\'', b);
    out->os_error = desc.substr(b, e == std::string::npos ? std::string::npos : e - b);
  }
  out->innermost = desc.empty() && has_minor ? std::string(minor) : desc;
  return 0;
}

}  // namespace

void fail(const std::string& what, const std::string& file, const std::string& object) {
  Chain chain;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_DOWNWARD, collect_error, &chain);
  H5Eclear2(H5E_DEFAULT);
  const std::string& cause = chain.os_error.empty() ? chain.innermost : chain.os_error;
  throw StorageError(cause.empty() ? what : what + ": " + cause, file, object, chain.text);
}

Hid checked(hid_t id, Hid::Closer closer, const char* what, const std::string& file,
            const std::string& object) {
  if (id < 0) fail(what, file, object);
  return Hid(id, closer);
}

// ---------------------------------------------------------------------------------- FileRef

FileRef::FileRef(hid_t id, std::string path) : id_(id), path_(std::move(path)) {
  init_thread();
  if (H5Iinc_ref(id_) < 0) fail("cannot reference the open file", path_, "");
}

FileRef& FileRef::operator=(FileRef&& o) noexcept {
  if (this != &o) {
    release_file(id_);
    id_ = std::exchange(o.id_, H5I_INVALID_HID);
    path_ = std::move(o.path_);
  }
  return *this;
}

FileRef::~FileRef() { release_file(id_); }

void flush_file(hid_t id, const std::string& path, Durability durability) {
  init_thread();
  if (const int err = reserve_allocation(id); err != 0)
    throw StorageError(std::string("cannot flush the file: ") + std::strerror(err) + " (nothing written: the file is as its last flush left it)", path, "/");
  check(H5Fflush(id, H5F_SCOPE_LOCAL), "cannot flush the file", path, "/");
  if (durability == Durability::power_loss) {
    void* handle = nullptr;
    check(H5Fget_vfd_handle(id, H5P_DEFAULT, &handle), "cannot get the file descriptor", path, "/");
    if (handle == nullptr || ::fsync(*static_cast<int*>(handle)) != 0)
      throw StorageError(std::string("fsync failed: ") + std::strerror(errno), path, "/");
  }
}

void FileRef::flush(Durability durability) const { flush_file(id_, path_, durability); }

// ------------------------------------------------------------------------------------ paths

std::string normalize(const std::string& path, const std::string& file) {
  std::string out;
  std::size_t i = 0;
  if (!path.empty() && path[0] == '/') i = 1;
  while (i < path.size()) {
    const std::size_t j = std::min(path.find('/', i), path.size());
    const std::string part = path.substr(i, j - i);
    if (part.empty() && j < path.size())
      throw StorageError("invalid object path (empty component)", file, path);
    if (part == "." || part == "..")
      throw StorageError("invalid object path ('.' and '..' are not allowed)", file, path);
    if (!part.empty()) out += "/" + part;
    i = j + 1;
  }
  return out.empty() ? "/" : out;
}

std::string join(const std::string& group, const std::string& name) {
  if (group.empty() || group == "/") return normalize(name, "");
  return normalize(group + "/" + name, "");
}

bool exists(hid_t file, const std::string& obj_path) {
  init_thread();
  if (obj_path == "/") return true;
  std::size_t pos = 0;
  while (true) {
    pos = obj_path.find('/', pos + 1);
    const std::string prefix = obj_path.substr(0, pos);
    const htri_t r = H5Lexists(file, prefix.c_str(), H5P_DEFAULT);
    if (r <= 0) {
      H5Eclear2(H5E_DEFAULT);
      return false;
    }
    if (pos == std::string::npos) break;
  }
  const htri_t r = H5Oexists_by_name(file, obj_path.c_str(), H5P_DEFAULT);
  if (r < 0) H5Eclear2(H5E_DEFAULT);
  return r > 0;
}

Hid group_create_plist(const std::string& file_name) {
  Hid gcpl = checked(H5Pcreate(H5P_GROUP_CREATE), H5Pclose, "cannot create a property list", file_name, "");
  check(H5Pset_link_creation_order(gcpl.get(), H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED),
        "cannot set link creation order", file_name, "");
  check(H5Pset_obj_track_times(gcpl.get(), 0), "cannot disable time tracking", file_name, "");
  return gcpl;
}

void ensure_group(hid_t file, const std::string& group_path, const std::string& file_name) {
  if (group_path == "/") return;
  Hid gcpl;
  std::size_t pos = 0;
  while (true) {
    pos = group_path.find('/', pos + 1);
    const std::string prefix = group_path.substr(0, pos);
    const htri_t r = H5Lexists(file, prefix.c_str(), H5P_DEFAULT);
    if (r < 0) fail("cannot look up", file_name, prefix);
    if (r == 0) {
      if (!gcpl.valid()) gcpl = group_create_plist(file_name);
      checked(H5Gcreate2(file, prefix.c_str(), H5P_DEFAULT, gcpl.get(), H5P_DEFAULT), H5Gclose,
              "cannot create group", file_name, prefix);
    } else {
      H5O_info_t info;
      if (H5Oget_info_by_name(file, prefix.c_str(), &info, H5P_DEFAULT) < 0)
        fail("cannot inspect", file_name, prefix);
      if (info.type != H5O_TYPE_GROUP)
        throw StorageError("exists and is not a group", file_name, prefix);
    }
    if (pos == std::string::npos) break;
  }
}

void ensure_parent(hid_t file, const std::string& obj_path, const std::string& file_name) {
  const std::size_t slash = obj_path.rfind('/');
  if (slash == 0 || slash == std::string::npos) return;
  ensure_group(file, obj_path.substr(0, slash), file_name);
}

namespace {
herr_t collect_name(hid_t, const char* name, const H5L_info_t*, void* client) {
  static_cast<std::vector<std::string>*>(client)->emplace_back(name);
  return 0;
}
}  // namespace

std::vector<std::string> list_children(hid_t file, const std::string& group_path,
                                       const std::string& file_name) {
  Hid group = checked(H5Gopen2(file, group_path.c_str(), H5P_DEFAULT), H5Gclose, "cannot open group",
                      file_name, group_path);
  Hid gcpl = checked(H5Gget_create_plist(group.get()), H5Pclose, "cannot inspect group", file_name,
                     group_path);
  unsigned flags = 0;
  check(H5Pget_link_creation_order(gcpl.get(), &flags), "cannot inspect group", file_name, group_path);
  const H5_index_t index = (flags & H5P_CRT_ORDER_INDEXED) ? H5_INDEX_CRT_ORDER : H5_INDEX_NAME;
  std::vector<std::string> names;
  hsize_t idx = 0;
  check(H5Literate(group.get(), index, H5_ITER_INC, &idx, collect_name, &names), "cannot list group",
        file_name, group_path);
  return names;
}

// ------------------------------------------------------------------------------- attributes

Hid vl_utf8_string_type(const std::string& file_name) {
  Hid t = checked(H5Tcopy(H5T_C_S1), H5Tclose, "cannot create string type", file_name, "");
  check(H5Tset_size(t.get(), H5T_VARIABLE), "cannot create string type", file_name, "");
  check(H5Tset_cset(t.get(), H5T_CSET_UTF8), "cannot create string type", file_name, "");
  return t;
}

namespace {
void delete_attr_if_exists(hid_t obj, const std::string& name, const std::string& file_name,
                           const std::string& obj_path) {
  const htri_t e = H5Aexists(obj, name.c_str());
  if (e < 0) fail("cannot look up attribute '" + name + "'", file_name, obj_path);
  if (e > 0) check(H5Adelete(obj, name.c_str()), "cannot replace attribute", file_name, obj_path);
}
}  // namespace

void set_string_attr(hid_t obj, const std::string& name, const std::string& value,
                     const std::string& file_name, const std::string& obj_path) {
  delete_attr_if_exists(obj, name, file_name, obj_path);
  Hid type = vl_utf8_string_type(file_name);
  Hid space = checked(H5Screate(H5S_SCALAR), H5Sclose, "cannot create dataspace", file_name, obj_path);
  Hid attr = checked(H5Acreate2(obj, name.c_str(), type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT),
                     H5Aclose, ("cannot create attribute '" + name + "'").c_str(), file_name, obj_path);
  const char* p = value.c_str();
  check(H5Awrite(attr.get(), type.get(), &p), "cannot write attribute", file_name, obj_path);
}

void set_strings_attr(hid_t obj, const std::string& name, const std::vector<std::string>& values,
                      const std::string& file_name, const std::string& obj_path) {
  delete_attr_if_exists(obj, name, file_name, obj_path);
  Hid type = vl_utf8_string_type(file_name);
  const hsize_t n = values.size();
  Hid space = checked(H5Screate_simple(1, &n, nullptr), H5Sclose, "cannot create dataspace", file_name,
                      obj_path);
  Hid attr = checked(H5Acreate2(obj, name.c_str(), type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT),
                     H5Aclose, ("cannot create attribute '" + name + "'").c_str(), file_name, obj_path);
  std::vector<const char*> ptrs;
  ptrs.reserve(values.size());
  for (const auto& v : values) ptrs.push_back(v.c_str());
  if (n > 0) check(H5Awrite(attr.get(), type.get(), ptrs.data()), "cannot write attribute", file_name, obj_path);
}

std::vector<std::string> get_strings_attr(hid_t obj, const std::string& name,
                                          const std::string& file_name, const std::string& obj_path) {
  Hid attr = checked(H5Aopen(obj, name.c_str(), H5P_DEFAULT), H5Aclose,
                     ("no attribute '" + name + "'").c_str(), file_name, obj_path);
  Hid type = checked(H5Aget_type(attr.get()), H5Tclose, "cannot read attribute type", file_name, obj_path);
  if (H5Tget_class(type.get()) != H5T_STRING)
    throw StorageError("attribute '" + name + "' is not a string", file_name, obj_path);
  Hid space = checked(H5Aget_space(attr.get()), H5Sclose, "cannot read attribute shape", file_name, obj_path);
  const hssize_t n = H5Sget_simple_extent_npoints(space.get());
  if (n < 0) fail("cannot read attribute shape", file_name, obj_path);
  std::vector<std::string> out;
  out.reserve(static_cast<std::size_t>(n));
  if (n == 0) return out;
  const htri_t is_vl = H5Tis_variable_str(type.get());
  if (is_vl < 0) fail("cannot read attribute type", file_name, obj_path);
  if (is_vl) {
    std::vector<char*> buf(static_cast<std::size_t>(n), nullptr);
    check(H5Aread(attr.get(), type.get(), buf.data()), ("cannot read attribute '" + name + "'").c_str(),
          file_name, obj_path);
    for (char* s : buf) out.emplace_back(s ? s : "");
    H5Dvlen_reclaim(type.get(), space.get(), H5P_DEFAULT, buf.data());
  } else {
    const std::size_t size = H5Tget_size(type.get());
    std::vector<char> buf(size * static_cast<std::size_t>(n));
    check(H5Aread(attr.get(), type.get(), buf.data()), ("cannot read attribute '" + name + "'").c_str(),
          file_name, obj_path);
    for (hssize_t i = 0; i < n; ++i) {
      const char* s = buf.data() + static_cast<std::size_t>(i) * size;
      out.emplace_back(s, strnlen(s, size));
    }
  }
  return out;
}

void write_meta(hid_t obj, const DatasetMeta& meta, const std::string& file_name,
                const std::string& obj_path) {
  set_string_attr(obj, "unit", meta.unit, file_name, obj_path);
  set_string_attr(obj, "description", meta.description, file_name, obj_path);
  if (!meta.frame.empty()) set_string_attr(obj, "frame", meta.frame, file_name, obj_path);
  if (!meta.components.empty()) set_string_attr(obj, "components", meta.components, file_name, obj_path);
}

// --------------------------------------------------------------------------------- datasets

Hid create_dataset(hid_t file, const std::string& path, hid_t file_type, hid_t mem_type,
                   const DatasetLayout& layout, const DatasetMeta& meta, const std::string& file_name) {
  init_thread();
  if (path == "/") throw StorageError("the root group is not a dataset", file_name, path);
  if (exists(file, path)) throw StorageError("already exists", file_name, path);
  ensure_parent(file, path, file_name);
  const int rank = static_cast<int>(layout.dims.size());
  Hid space;
  if (rank == 0) {
    space = checked(H5Screate(H5S_SCALAR), H5Sclose, "cannot create dataspace", file_name, path);
  } else {
    const hsize_t* maxdims = layout.maxdims.empty() ? nullptr : layout.maxdims.data();
    space = checked(H5Screate_simple(rank, layout.dims.data(), maxdims), H5Sclose, "cannot create dataspace",
                    file_name, path);
  }
  Hid dcpl = checked(H5Pcreate(H5P_DATASET_CREATE), H5Pclose, "cannot create a property list", file_name, path);
  check(H5Pset_obj_track_times(dcpl.get(), 0), "cannot disable time tracking", file_name, path);
  if (!layout.chunk.empty()) {
    check(H5Pset_chunk(dcpl.get(), rank, layout.chunk.data()), "cannot set chunking", file_name, path);
    if (layout.compress) {
      check(H5Pset_shuffle(dcpl.get()), "cannot set the shuffle filter", file_name, path);
      check(H5Pset_deflate(dcpl.get(), static_cast<unsigned>(layout.deflate_level)), "cannot set the deflate filter", file_name, path);
    }
  }
  if (layout.fill != nullptr)
    check(H5Pset_fill_value(dcpl.get(), mem_type, layout.fill), "cannot set the fill value", file_name, path);
  if (layout.alloc_early) {
    check(H5Pset_alloc_time(dcpl.get(), H5D_ALLOC_TIME_EARLY), "cannot set allocation time", file_name, path);
    check(H5Pset_fill_time(dcpl.get(), H5D_FILL_TIME_ALLOC), "cannot set fill time", file_name, path);
  }
  Hid dapl = checked(H5Pcreate(H5P_DATASET_ACCESS), H5Pclose, "cannot create a property list", file_name, path);
  if (layout.no_chunk_cache)
    check(H5Pset_chunk_cache(dapl.get(), 0, 0, H5D_CHUNK_CACHE_W0_DEFAULT), "cannot set the chunk cache", file_name,
          path);
  Hid dset = checked(H5Dcreate2(file, path.c_str(), file_type, space.get(), H5P_DEFAULT, dcpl.get(), dapl.get()),
                     H5Dclose, "cannot create dataset", file_name, path);
  write_meta(dset.get(), meta, file_name, path);
  return dset;
}

Hid open_dataset(hid_t file, const std::string& path, const std::string& file_name) {
  init_thread();
  return checked(H5Dopen2(file, path.c_str(), H5P_DEFAULT), H5Dclose, "cannot open dataset", file_name, path);
}

std::vector<hsize_t> extent(hid_t dset, const std::string& file_name, const std::string& obj_path) {
  Hid space = checked(H5Dget_space(dset), H5Sclose, "cannot read dataset shape", file_name, obj_path);
  const int rank = H5Sget_simple_extent_ndims(space.get());
  if (rank < 0) fail("cannot read dataset shape", file_name, obj_path);
  std::vector<hsize_t> dims(static_cast<std::size_t>(rank));
  if (rank > 0 && H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr) < 0)
    fail("cannot read dataset shape", file_name, obj_path);
  return dims;
}

std::vector<hsize_t> chunk_shape(const std::vector<hsize_t>& dims, std::size_t elem_size,
                                 std::size_t target_bytes) {
  std::vector<hsize_t> chunk(dims.size());
  for (std::size_t i = 0; i < dims.size(); ++i) chunk[i] = std::max<hsize_t>(dims[i], 1);
  for (std::size_t i = 0; i < chunk.size(); ++i) {
    hsize_t rest = elem_size;
    for (std::size_t j = i + 1; j < chunk.size(); ++j) rest *= chunk[j];
    const hsize_t c = std::max<hsize_t>(1, target_bytes / rest);
    if (c >= chunk[i]) break;  // the whole remaining block fits
    chunk[i] = c;
    if (rest <= target_bytes) break;
  }
  return chunk;
}

template <class T>
std::vector<T> read_1d(hid_t dset, const std::string& file_name, const std::string& obj_path) {
  const auto dims = extent(dset, file_name, obj_path);
  if (dims.size() != 1) throw StorageError("expected a 1-D dataset", file_name, obj_path);
  std::vector<T> out(dims[0]);
  if (!out.empty())
    check(H5Dread(dset, mem_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()), "cannot read dataset",
          file_name, obj_path);
  return out;
}

template <class T>
std::vector<T> read_1d_prefix(hid_t dset, std::uint64_t n, const std::string& file_name, const std::string& obj_path) {
  const auto dims = extent(dset, file_name, obj_path);
  if (dims.size() != 1) throw StorageError("expected a 1-D dataset", file_name, obj_path);
  if (n > dims[0])
    throw StorageError("has " + std::to_string(dims[0]) + " rows, fewer than the " + std::to_string(n) + " to read", file_name,
                       obj_path);
  std::vector<T> out(n);
  if (n == 0) return out;
  const hsize_t start = 0, count = n;
  Hid fspace = checked(H5Dget_space(dset), H5Sclose, "cannot read dataset shape", file_name, obj_path);
  check(H5Sselect_hyperslab(fspace.get(), H5S_SELECT_SET, &start, nullptr, &count, nullptr), "cannot select rows", file_name,
        obj_path);
  Hid mspace = checked(H5Screate_simple(1, &count, nullptr), H5Sclose, "cannot create dataspace", file_name, obj_path);
  check(H5Dread(dset, mem_type<T>(), mspace.get(), fspace.get(), H5P_DEFAULT, out.data()), "cannot read dataset", file_name,
        obj_path);
  return out;
}

template std::vector<double> read_1d_prefix<double>(hid_t, std::uint64_t, const std::string&, const std::string&);
template std::vector<std::int64_t> read_1d_prefix<std::int64_t>(hid_t, std::uint64_t, const std::string&, const std::string&);

template std::vector<double> read_1d<double>(hid_t, const std::string&, const std::string&);
template std::vector<std::int64_t> read_1d<std::int64_t>(hid_t, const std::string&, const std::string&);
template std::vector<std::int32_t> read_1d<std::int32_t>(hid_t, const std::string&, const std::string&);
template std::vector<std::int8_t> read_1d<std::int8_t>(hid_t, const std::string&, const std::string&);

}  // namespace uamc::storage::detail
