// Storage layer: a small RAII wrapper over the HDF5 C library.
//
// Storage knows neither the plant nor the controller: it deals in files, groups, named
// datasets (numeric arrays and UTF-8 strings) and attributes. The layouts built from these
// pieces are specified in docs/FORMAT.md; the classes that write them live next to this
// header (series_writer.h, trial_table.h, append_table.h, file_header.h).
//
// Object paths are HDF5 paths inside the file, "/a/b/c" (a leading '/' is optional; "/" is
// the root group). Groups are created on demand for nested paths. Every group this layer
// creates tracks link creation order, so `list()` returns children in the order they were
// written; no object carries modification times, so the same content gives the same bytes.
//
// Errors: every failure throws StorageError with the file path, the object path, the
// operation and its cause on one line, and the HDF5 error stack apart (StorageError::chain). HDF5's own printing to stderr is switched off (per thread).
//
// Threads: the HDF5 build is thread-safe (one global lock), but these objects are not:
// use one object from one thread at a time.
#pragma once

#include <concepts>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace uamc::storage {

/// what(): one line, "FILE: 'OBJECT': OPERATION: CAUSE" (the cause: the operating system's
/// message such as "No space left on device" when HDF5 quotes one, else the innermost HDF5
/// frame). chain(): HDF5's whole error stack, one frame per line (`uamc --verbose`).
class StorageError : public std::runtime_error {
 public:
  StorageError(const std::string& message, std::string file, std::string object = {}, std::string chain = {});
  const std::string& file() const { return file_; }      // file path ("" if unknown)
  const std::string& object() const { return object_; }  // object path in the file ("" if none)
  const std::string& chain() const { return chain_; }    // HDF5 error stack ("" if none)

 private:
  std::string file_;
  std::string object_;
  std::string chain_;
};

/// Shape of a dataset; empty = scalar.
using Dims = std::vector<std::uint64_t>;

/// The attributes every dataset carries (docs/FORMAT.md): `unit` and `description` always,
/// `frame` and `components` only when non-empty.
struct DatasetMeta {
  // A constructor (not an aggregate) so that {"m", "position"} leaves out the optional
  // fields without -Wmissing-field-initializers noise in every caller.
  DatasetMeta(std::string unit_ = "1", std::string description_ = {}, std::string frame_ = {},
              std::string components_ = {})
      : unit(std::move(unit_)), description(std::move(description_)), frame(std::move(frame_)),
        components(std::move(components_)) {}
  std::string unit;
  std::string description;
  std::string frame;       // "W", "B", ... ("" = not a vector in a frame)
  std::string components;  // e.g. "x,y,z"
};

/// Element types of numeric datasets (docs/FORMAT.md allows exactly these).
template <class T>
concept StorageScalar = std::same_as<T, double> || std::same_as<T, std::int64_t> ||
                        std::same_as<T, std::int32_t> || std::same_as<T, std::int8_t>;

/// A whole numeric dataset read back: row-major data and its shape.
template <StorageScalar T>
struct Array {
  std::vector<T> data;
  Dims dims;
};

/// How far a flush goes. `process_crash`: the data reaches the operating system (survives
/// kill -9 of this process). `power_loss`: additionally fsync(2) (survives an OS crash or a
/// power cut, at the cost of a disk round trip).
enum class Durability { process_crash, power_loss };

class H5File {
 public:
  /// Creates a new file. Refuses an existing file unless `overwrite` (StorageError naming it).
  static H5File create(const std::string& path, bool overwrite);
  static H5File open_rw(const std::string& path);
  static H5File open_ro(const std::string& path);

  H5File(H5File&& other) noexcept;
  H5File& operator=(H5File&& other) noexcept;
  H5File(const H5File&) = delete;
  H5File& operator=(const H5File&) = delete;
  ~H5File();  // closes, ignoring errors (call close() to see them)

  const std::string& path() const { return path_; }
  bool writable() const { return writable_; }
  bool is_open() const { return id_ >= 0; }

  /// Writes every cached raw-data chunk and dirty metadata entry to the file.
  void flush(Durability durability = Durability::process_crash);
  /// Closes the file. Objects that hold it (SeriesWriter, TrialTable, AppendTable) keep the
  /// underlying HDF5 file open until they are destroyed.
  void close();

  // ---- structure
  bool has(const std::string& obj_path) const;  // a link of that path resolves to an object
  bool is_group(const std::string& obj_path) const;
  bool is_dataset(const std::string& obj_path) const;
  void create_group(const std::string& group_path);  // with parents; no-op when it exists
  /// Child link names of a group, in creation order when tracked, else by name.
  std::vector<std::string> list(const std::string& group_path) const;
  /// Removes a link (the space is not reclaimed in the file; use h5repack for that).
  void remove(const std::string& obj_path);

  // ---- attributes (on groups, datasets or the root "/"); set_* replaces an existing one.
  // A numeric attribute of the same type and shape is overwritten in place (nothing is
  // allocated in the file: create such attributes early when a full disk must not fail
  // later updates).
  // Integer attributes are written with the width of the argument type: pass int8_t{1}
  // for an int8 flag, std::int64_t for int64.
  void set_attr(const std::string& obj_path, const std::string& name, const std::string& value);
  void set_attr(const std::string& obj_path, const std::string& name, const char* value);
  void set_attr(const std::string& obj_path, const std::string& name, double value);
  void set_attr(const std::string& obj_path, const std::string& name, std::int64_t value);
  void set_attr(const std::string& obj_path, const std::string& name, std::int32_t value);
  void set_attr(const std::string& obj_path, const std::string& name, std::int8_t value);
  void set_attr(const std::string& obj_path, const std::string& name,
                const std::vector<std::string>& values);
  void set_attr(const std::string& obj_path, const std::string& name,
                const std::vector<double>& values);
  void set_attr(const std::string& obj_path, const std::string& name,
                const std::vector<std::int64_t>& values);

  bool has_attr(const std::string& obj_path, const std::string& name) const;
  std::vector<std::string> attr_names(const std::string& obj_path) const;  // by name
  std::string get_attr_string(const std::string& obj_path, const std::string& name) const;
  double get_attr_double(const std::string& obj_path, const std::string& name) const;
  /// Any integer attribute (int8 ... int64), converted.
  std::int64_t get_attr_int64(const std::string& obj_path, const std::string& name) const;
  std::vector<std::string> get_attr_strings(const std::string& obj_path, const std::string& name) const;
  std::vector<double> get_attr_doubles(const std::string& obj_path, const std::string& name) const;
  std::vector<std::int64_t> get_attr_int64s(const std::string& obj_path, const std::string& name) const;

  // ---- string datasets: scalar, variable-length UTF-8. Refuses an existing path.
  void write_string(const std::string& dataset_path, const std::string& text,
                    const DatasetMeta& meta = {});
  std::string read_string(const std::string& dataset_path) const;

  // ---- numeric arrays, row-major, any rank. Larger than 4 KiB: chunked (~256 KiB chunks
  // along the leading dimensions), shuffle + deflate level 4; smaller: contiguous.
  // Refuses an existing path.
  template <StorageScalar T>
  void write_array(const std::string& dataset_path, const T* data, const Dims& dims,
                   const DatasetMeta& meta = {});
  template <StorageScalar T>
  void write_array(const std::string& dataset_path, const std::vector<T>& data,
                   const DatasetMeta& meta = {}) {
    write_array(dataset_path, data.data(), Dims{data.size()}, meta);
  }
  /// Reads a whole dataset converting to T. Integer datasets read as double too; floating
  /// point datasets refuse an integer T.
  template <StorageScalar T>
  Array<T> read_array(const std::string& dataset_path) const;
  Array<double> read_array_double(const std::string& p) const { return read_array<double>(p); }
  Array<std::int64_t> read_array_int64(const std::string& p) const { return read_array<std::int64_t>(p); }
  Array<std::int32_t> read_array_int32(const std::string& p) const { return read_array<std::int32_t>(p); }
  Array<std::int8_t> read_array_int8(const std::string& p) const { return read_array<std::int8_t>(p); }

  /// Overwrites every element of an existing numeric dataset of the same element count (in
  /// place: no allocation in the file).
  void overwrite_array(const std::string& dataset_path, const std::vector<std::int64_t>& data);

  Dims dims(const std::string& dataset_path) const;
  /// unit/description/frame/components of a dataset ("" for those absent).
  DatasetMeta read_meta(const std::string& dataset_path) const;

  /// The HDF5 file id (hid_t), for the classes of this layer. Not part of the stable API.
  std::int64_t native_id() const { return id_; }

 private:
  H5File(std::int64_t id, std::string path, bool writable);
  std::int64_t id_ = -1;
  std::string path_;
  bool writable_ = false;
};

/// Call first in main(), before any other HDF5 call: the library then does not clean up at
/// exit, where HDF5 1.10 crashes on a file whose close failed (a full disk).
void skip_library_cleanup_at_exit();

/// Deep-copies a group or dataset (with attributes and everything below it) from `src` to
/// `dst` (H5Ocopy); parents of `dst_path` are created; `dst_path` must not exist. `src` and
/// `dst` may be the same file.
void copy_object(const H5File& src, const std::string& src_path, H5File& dst,
                 const std::string& dst_path);

}  // namespace uamc::storage
