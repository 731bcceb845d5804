// Internal to src/storage: RAII handles, error translation and dataset creation on top of the
// HDF5 C API. Not included by any public header, so users of uamc_storage never see hdf5.h.
#pragma once

#include <hdf5.h>

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "storage/h5file.h"

namespace uamc::storage::detail {

static_assert(sizeof(hid_t) == sizeof(std::int64_t), "hid_t is int64_t in HDF5 1.10");

/// Switches off HDF5's automatic error printing for the calling thread (error stacks, and
/// their auto-print settings, are per thread in the thread-safe build). Cheap after the first
/// call on a thread; every entry point of the layer calls it.
void init_thread();

/// Builds a StorageError from the current HDF5 error stack (and clears it).
[[noreturn]] void fail(const std::string& what, const std::string& file, const std::string& object);

/// Owning HDF5 identifier.
class Hid {
 public:
  using Closer = herr_t (*)(hid_t);
  Hid() = default;
  Hid(hid_t id, Closer closer) : id_(id), closer_(closer) {}
  Hid(Hid&& o) noexcept : id_(std::exchange(o.id_, H5I_INVALID_HID)), closer_(o.closer_) {}
  Hid& operator=(Hid&& o) noexcept {
    if (this != &o) {
      reset();
      id_ = std::exchange(o.id_, H5I_INVALID_HID);
      closer_ = o.closer_;
    }
    return *this;
  }
  Hid(const Hid&) = delete;
  Hid& operator=(const Hid&) = delete;
  ~Hid() { reset(); }
  hid_t get() const { return id_; }
  bool valid() const { return id_ >= 0; }
  void reset() {
    if (id_ >= 0 && closer_) closer_(id_);
    id_ = H5I_INVALID_HID;
  }

 private:
  hid_t id_ = H5I_INVALID_HID;
  Closer closer_ = nullptr;
};

/// Throws (with the HDF5 stack) when `id` < 0, else wraps it.
Hid checked(hid_t id, Hid::Closer closer, const char* what, const std::string& file,
            const std::string& object);
inline void check(herr_t status, const char* what, const std::string& file, const std::string& object) {
  if (status < 0) fail(what, file, object);
}

/// A second reference to an open file id, released on destruction: lets a table or writer
/// keep the file open whatever happens to the H5File object.
class FileRef {
 public:
  FileRef() = default;
  FileRef(hid_t id, std::string path);
  FileRef(FileRef&& o) noexcept
      : id_(std::exchange(o.id_, H5I_INVALID_HID)), path_(std::move(o.path_)) {}
  FileRef& operator=(FileRef&& o) noexcept;
  FileRef(const FileRef&) = delete;
  FileRef& operator=(const FileRef&) = delete;
  ~FileRef();
  hid_t id() const { return id_; }
  const std::string& path() const { return path_; }
  void flush(Durability durability) const;

 private:
  hid_t id_ = H5I_INVALID_HID;
  std::string path_;
};

/// H5Fflush, then fsync(2) for Durability::power_loss. Reserves the file's space first
/// (reserve_allocation) and fails, writing nothing, when the disk has no room for it.
void flush_file(hid_t id, const std::string& path, Durability durability);

/// (file_space.cpp) Reserves the blocks of a writable file up to its end of allocation, so
/// that a flush or close cannot fail half way on a full disk. 0, or the errno (ENOSPC, EDQUOT).
int reserve_allocation(hid_t id);
/// Makes every later write of HDF5 to this file fail (the file stays as on disk now).
void disable_writes(hid_t id);
/// Drops one reference to a file id (H5File, FileRef); the last one closes the file, with
/// its writes disabled if its space cannot be reserved. Errors ignored (destructors).
void release_file(hid_t id);

/// "a/b" and "/a/b/" -> "/a/b"; "" -> "/". Refuses "//" and empty components.
std::string normalize(const std::string& path, const std::string& file);
std::string join(const std::string& group, const std::string& name);  // normalized
/// Creates every missing group on the way to (and including) `group_path`.
void ensure_group(hid_t file, const std::string& group_path, const std::string& file_name);
/// Creates the parent groups of `obj_path`.
void ensure_parent(hid_t file, const std::string& obj_path, const std::string& file_name);
bool exists(hid_t file, const std::string& obj_path);
std::vector<std::string> list_children(hid_t file, const std::string& group_path,
                                       const std::string& file_name);

/// Creation property list for groups: link creation order tracked and indexed, no times.
Hid group_create_plist(const std::string& file_name);

Hid vl_utf8_string_type(const std::string& file_name);

struct DatasetLayout {
  std::vector<hsize_t> dims;
  std::vector<hsize_t> maxdims;  // empty = dims (fixed size)
  std::vector<hsize_t> chunk;    // empty = contiguous
  bool compress = false;         // shuffle + deflate(deflate_level); needs chunk
  int deflate_level = 4;
  bool alloc_early = false;      // allocate every chunk at creation (fill values written)
  const void* fill = nullptr;    // fill value in `mem_type` (nullptr = library default 0)
  bool no_chunk_cache = false;   // for datasets written in whole chunks, once: no caching
};

/// Creates a dataset (parents on demand; refuses an existing path) and writes the meta
/// attributes.
Hid create_dataset(hid_t file, const std::string& path, hid_t file_type, hid_t mem_type,
                   const DatasetLayout& layout, const DatasetMeta& meta, const std::string& file_name);
Hid open_dataset(hid_t file, const std::string& path, const std::string& file_name);

/// Attribute helpers working on an open object.
void set_string_attr(hid_t obj, const std::string& name, const std::string& value,
                     const std::string& file_name, const std::string& obj_path);
void set_strings_attr(hid_t obj, const std::string& name, const std::vector<std::string>& values,
                      const std::string& file_name, const std::string& obj_path);
std::vector<std::string> get_strings_attr(hid_t obj, const std::string& name,
                                          const std::string& file_name, const std::string& obj_path);
void write_meta(hid_t obj, const DatasetMeta& meta, const std::string& file_name,
                const std::string& obj_path);

/// Current extent of a dataset.
std::vector<hsize_t> extent(hid_t dset, const std::string& file_name, const std::string& obj_path);

/// Chunk shape for an array of `dims` with elements of `elem_size` bytes, about
/// `target_bytes`: trailing dimensions whole, leading ones cut.
std::vector<hsize_t> chunk_shape(const std::vector<hsize_t>& dims, std::size_t elem_size,
                                 std::size_t target_bytes);

/// Native memory type and little-endian file type of a StorageScalar.
template <class T> hid_t mem_type();
template <class T> hid_t file_type();
template <> inline hid_t mem_type<double>() { return H5T_NATIVE_DOUBLE; }
template <> inline hid_t mem_type<std::int64_t>() { return H5T_NATIVE_INT64; }
template <> inline hid_t mem_type<std::int32_t>() { return H5T_NATIVE_INT32; }
template <> inline hid_t mem_type<std::int8_t>() { return H5T_NATIVE_INT8; }
template <> inline hid_t file_type<double>() { return H5T_IEEE_F64LE; }
template <> inline hid_t file_type<std::int64_t>() { return H5T_STD_I64LE; }
template <> inline hid_t file_type<std::int32_t>() { return H5T_STD_I32LE; }
template <> inline hid_t file_type<std::int8_t>() { return H5T_STD_I8LE; }

/// Reads a 1-D dataset converting to T.
template <class T>
std::vector<T> read_1d(hid_t dset, const std::string& file_name, const std::string& obj_path);
/// Reads the first `n` elements of a 1-D dataset (n <= extent), touching no storage past them.
template <class T>
std::vector<T> read_1d_prefix(hid_t dset, std::uint64_t n, const std::string& file_name, const std::string& obj_path);

}  // namespace uamc::storage::detail
