// Output files that appear whole or not at all: written under a temporary name beside the
// target and renamed over it only when complete, so bad input, a crash or a signal never
// leaves a partial file under the user's name.
#pragma once

#include <string>

#include "storage/h5file.h"

namespace uamc {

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

 private:
  std::string target_, temp_;
  bool committed_ = false;
};

/// Root attributes every uamc file carries (docs/FORMAT.md): format, format_version,
/// uamc_version, git_revision, created_utc, command_line.
void write_file_header(storage::H5File& f, const std::string& format, const std::string& command_line);

/// The command line of this process, for file headers (set once by main()).
void set_command_line(int argc, char** argv);
const std::string& command_line();

/// Reads a whole text file (InputError naming the file when it cannot be read).
std::string read_text_file(const std::string& path);

}  // namespace uamc
