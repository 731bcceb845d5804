// Who may write an output: the lock on an output name, and the identity of the in-progress
// file a command writes (docs/CLUSTER.md, "File systems and locks").
#pragma once

#include <sys/types.h>

#include <condition_variable>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>

namespace uamc {

/// How an output is locked.
///   * `flock`: flock(2) on OUT.lock (local disks, NFSv4, GPFS, Lustre mounted with `flock`).
///   * `exclusive_file`: where flock(2) is not supported (Lustre `noflock` returns ENOSYS, some
///     NFS mounts ENOLCK): OUT.lock is created with O_CREAT|O_EXCL, which is atomic on every
///     POSIX file system, and holds its owner (host, pid, token). Its owner touches it every
///     kHeartbeatSeconds; a lock left by a process of this host that no longer runs, or not
///     touched for kStaleSeconds (its owner's host is gone), is stale and taken over.
///   * `none`: `--no-lock`, the user's choice.
enum class LockMode { flock, exclusive_file, none };

/// An exclusive lock on an output name, held while a command writes it, so that a second
/// `uamc run/tune -o OUT` (even with --overwrite) refuses to start instead of deleting or
/// renaming the first one's file. OUT.lock holds its owner ("uamc-lock", host, pid, token)
/// and is removed on release.
class OutputLock {
 public:
  static constexpr int kHeartbeatSeconds = 60;
  static constexpr int kStaleSeconds = 600;  // ten beats missed: also tolerates clock skew between hosts
  /// Throws OutputBusy naming the output, the owner's host and pid when another process
  /// holds it. `enabled` false (--no-lock): no lock (mode `none`).
  explicit OutputLock(const std::string& output, bool enabled = true);
  ~OutputLock();
  OutputLock(const OutputLock&) = delete;
  OutputLock& operator=(const OutputLock&) = delete;
  static std::string lock_path(const std::string& output) { return output + ".lock"; }
  LockMode mode() const { return mode_; }
  /// One line for stderr when the lock is not flock ("" with flock): which lock is used and why.
  const std::string& note() const { return note_; }
  /// The owner's token written in the lock file (random, per lock).
  const std::string& token() const { return token_; }

 private:
  void take_flock(const std::string& output);
  bool take_exclusive(const std::string& output);  // false: a stale lock was removed, retry
  void heartbeat();                                // exclusive_file: touches the lock file
  std::string path_, token_, note_;
  int fd_ = -1;
  LockMode mode_ = LockMode::none;
  bool owns_file_ = false;
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stopping_ = false;
  std::thread beat_;
};

/// Another process is writing this output (exit code 1: not bad input).
struct OutputBusy : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// The in-progress file was removed or replaced by another process while this one wrote it
/// (exit code 1). The message says where this process's records were saved, if they were.
struct OutputReplaced : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// The identity of the in-progress file a command writes: the file (device and inode) that
/// was at `path` when the command opened it, held open so that its inode cannot be reused.
/// `rename_to` renames `path` only if it is still that file; otherwise nothing is renamed,
/// this process's file (open here, even if unlinked) is copied to `path`.orphan-PID and
/// OutputReplaced is thrown. Never renames a file this process does not own.
class OwnedFile {
 public:
  OwnedFile() = default;
  explicit OwnedFile(const std::string& path);  // opens `path` (runtime_error if it cannot)
  ~OwnedFile();
  OwnedFile(OwnedFile&& o) noexcept;
  OwnedFile& operator=(OwnedFile&& o) noexcept;
  OwnedFile(const OwnedFile&) = delete;
  OwnedFile& operator=(const OwnedFile&) = delete;
  /// Throws OutputReplaced (after saving a copy) when `path` is not this file any more.
  void require_still_mine(const std::string& what) const;
  /// require_still_mine, then rename(2) onto `target`.
  void rename_to(const std::string& target, const std::string& what) const;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  int fd_ = -1;
  dev_t dev_ = 0;
  ino_t ino_ = 0;
};

}  // namespace uamc
