// The output policy of every command that writes a file.
//   * Files that appear whole or not at all (sim, replay, merge: AtomicOutput): written
//     under a temporary name beside the target and renamed over it only when complete, so
//     bad input, a crash or a signal never leaves a partial file under the user's name.
//   * Resumable outputs (run, tune: choose_output_file): written as OUT.part, renamed to OUT
//     when complete; an existing OUT or OUT.part is refused unless --overwrite or --resume.
#pragma once

#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "storage/output_lock.h"
#include "storage/h5file.h"

namespace uamc {

/// Path of the in-progress file of a resumable output (renamed to the output when complete).
std::string in_progress_path(const std::string& output);

/// Refuses (InputError naming `option` and the path: exit 2), before any work, an output
/// path that cannot be written: an empty path, a folder, a path under a file (its parent,
/// or a parent's parent, is a regular file), or a path naming one of `inputs` (the scenario,
/// campaign, results or tuning files the command reads, compared as files so that another
/// spelling of the same file is caught; also its .part), even with --overwrite. With
/// `folder`, the output is a folder (`report -o DIR`): an existing regular file is refused.
void check_output_path(const std::string& output, const std::vector<std::string>& inputs, const std::string& option = "-o",
                       bool folder = false);

/// The file a resumable command (`run`, `tune`) writes, by the output policy: an existing
/// output or in-progress file is refused unless --overwrite (start over) or --resume
/// (continue it; `fresh` is then false). Creates the output's folder. `what` names the
/// command in messages ("run", "tuning"). `lock` false (--no-lock): no lock. Where the lock
/// is not flock(2), says so on stderr (OutputLock::note).
struct OutputFile {
  std::string path;
  bool fresh = true;
  std::unique_ptr<OutputLock> lock;  // held until the OutputFile is destroyed
};
OutputFile choose_output_file(const std::string& output, bool overwrite, bool resume, const std::string& what,
                              bool lock = true);

/// Creates the in-progress file whole or not at all: `layout` writes it under a temporary
/// name beside `path`, which is flushed, closed and renamed to `path`; a kill or a full disk
/// during creation leaves no file (never a `.part` that cannot be opened).
void create_whole(const std::string& path, const std::function<void(storage::H5File&)>& layout);

/// Before a --resume opens `path` for writing: refuses (runtime_error or StorageError, exit 1,
/// the file unchanged) an empty file or one HDF5 cannot open.
void require_openable(const std::string& path);

class AtomicOutput {
 public:
  /// Refuses (InputError naming the path) an existing `target` unless `overwrite`.
  AtomicOutput(std::string target, bool overwrite);
  ~AtomicOutput();  // removes the temporary file unless committed
  AtomicOutput(const AtomicOutput&) = delete;
  AtomicOutput& operator=(const AtomicOutput&) = delete;
  const std::string& temp_path() const { return temp_; }
  const std::string& target() const { return target_; }
  /// Renames the temporary file onto the target.
  void commit();
  /// `e` (a failure while writing the temporary file) again, saying which output it was for
  /// and that nothing was written under its name.
  [[noreturn]] void rethrow(const storage::StorageError& e) const;

 private:
  std::string target_, temp_;
  bool committed_ = false;
};

/// Root attributes every uamc file carries (docs/FORMAT.md): format, format_version,
/// uamc_version, git_revision, created_utc, command_line.
void write_file_header(storage::H5File& f, const std::string& format, const std::string& command_line);

/// The command line of this process (its arguments joined by spaces), for file headers.
std::string command_line();

/// Reads a whole text file (InputError naming the file when it cannot be read).
std::string read_text_file(const std::string& path);

}  // namespace uamc
