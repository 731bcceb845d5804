#include "storage/output_lock.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <ctime>
#include <random>
#include <sstream>
#include <utility>

namespace uamc {

namespace {

std::string host_name() {
  char buf[256] = {0};
  if (::gethostname(buf, sizeof buf - 1) != 0) return "?";
  return buf;
}

std::string random_token() {
  std::random_device rd;  // the kernel's entropy pool
  std::ostringstream s;
  s << std::hex;
  for (int i = 0; i < 4; ++i) s << rd();
  return s.str();
}

/// The owner recorded in a lock file: "uamc-lock\nhost H\npid P\ntoken T\n". flock(1) or an
/// older uamc leave other contents (a bare pid): `pid` is then what the first line says.
struct Owner {
  std::string host, pid, token;
  bool parsed = false;
};

Owner read_owner(int fd) {
  char buf[512] = {0};
  const ssize_t n = ::pread(fd, buf, sizeof buf - 1, 0);
  Owner o;
  if (n <= 0) return o;
  std::istringstream in(std::string(buf, static_cast<std::size_t>(n)));
  std::string line;
  std::getline(in, line);
  if (line != "uamc-lock") {
    o.pid = line;
    return o;
  }
  while (std::getline(in, line)) {
    const auto sp = line.find(' ');
    if (sp == std::string::npos) continue;
    const std::string k = line.substr(0, sp), v = line.substr(sp + 1);
    if (k == "host") o.host = v;
    else if (k == "pid") o.pid = v;
    else if (k == "token") o.token = v;
  }
  o.parsed = !o.pid.empty() && !o.token.empty();
  return o;
}

std::string owner_text(const std::string& token) {
  return "uamc-lock\nhost " + host_name() + "\npid " + std::to_string(::getpid()) + "\ntoken " + token + "\n";
}

bool write_owner(int fd, const std::string& token) {
  const std::string t = owner_text(token);
  return ::ftruncate(fd, 0) == 0 && ::pwrite(fd, t.data(), t.size(), 0) == static_cast<ssize_t>(t.size()) && ::fsync(fd) == 0;
}

/// flock(2) is not supported by this file system (as opposed to: the lock is taken).
bool flock_unsupported(int err) { return err == ENOSYS || err == ENOLCK || err == EOPNOTSUPP || err == EINVAL; }

/// A process of this host with that pid runs (or may: any error but ESRCH counts as running).
bool alive_here(const std::string& pid) {
  char* end = nullptr;
  const long p = std::strtol(pid.c_str(), &end, 10);
  if (end == pid.c_str() || *end != '\0' || p <= 0) return true;
  return !(::kill(static_cast<pid_t>(p), 0) != 0 && errno == ESRCH);
}

}  // namespace

OutputLock::OutputLock(const std::string& output, bool enabled) : path_(lock_path(output)) {
  if (!enabled) {
    mode_ = LockMode::none;
    path_.clear();
    note_ = output + ": not locked (--no-lock): nothing stops another process from writing this output at the same time";
    return;
  }
  token_ = random_token();
  take_flock(output);
  if (mode_ == LockMode::flock) return;
  for (int attempt = 0; attempt < 10; ++attempt)
    if (take_exclusive(output)) {
      beat_ = std::thread([this] { heartbeat(); });
      return;
    }
  throw std::runtime_error(path_ + ": cannot take the output's lock (a stale lock kept coming back)");
}

void OutputLock::take_flock(const std::string& output) {
  for (int attempt = 0; attempt < 100; ++attempt) {
    fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) throw std::runtime_error(path_ + ": cannot create the output's lock file: " + std::strerror(errno));
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      const int err = errno;
      if (err == EWOULDBLOCK) {
        const Owner o = read_owner(fd_);
        ::close(fd_);
        fd_ = -1;
        throw OutputBusy(output + ": another uamc process (pid " + (o.pid.empty() ? "?" : o.pid) + ") is writing this output" +
                         (o.host.empty() ? "" : " on host " + o.host) +
                         "; wait for it to finish, or choose another -o (lock file " + path_ + ")");
      }
      if (!flock_unsupported(err)) {
        ::close(fd_);
        fd_ = -1;
        throw std::runtime_error(path_ + ": cannot lock the output: " + std::strerror(err));
      }
      // No flock on this file system: the lock file becomes the lock (take_exclusive). Remove
      // the file just created if it is empty (an empty file is nobody's lock).
      struct stat st {};
      const bool empty = ::fstat(fd_, &st) == 0 && st.st_size == 0;
      ::close(fd_);
      fd_ = -1;
      if (empty) ::unlink(path_.c_str());
      mode_ = LockMode::exclusive_file;
      note_ = output + ": this file system does not support flock(2) (" + std::strerror(err) +
              "); the output is locked by the exclusive lock file " + path_ + " instead (docs/CLUSTER.md)";
      return;
    }
    // The owner before us may have removed the lock file after we opened it: then we hold a
    // lock on a file nobody else sees; take the one under the name.
    struct stat a {}, b {};
    if (::fstat(fd_, &a) == 0 && ::stat(path_.c_str(), &b) == 0 && a.st_ino == b.st_ino && a.st_dev == b.st_dev) {
      (void)write_owner(fd_, token_);
      mode_ = LockMode::flock;
      owns_file_ = true;
      return;
    }
    ::close(fd_);
    fd_ = -1;
  }
  throw std::runtime_error(path_ + ": cannot take the output's lock");
}

bool OutputLock::take_exclusive(const std::string& output) {
  fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd_ >= 0) {
    if (!write_owner(fd_, token_)) {
      const int err = errno;
      ::close(fd_);
      fd_ = -1;
      ::unlink(path_.c_str());
      throw std::runtime_error(path_ + ": cannot write the output's lock file: " + std::strerror(err));
    }
    owns_file_ = true;
    return true;
  }
  if (errno != EEXIST) throw std::runtime_error(path_ + ": cannot create the output's lock file: " + std::strerror(errno));
  const int fd = ::open(path_.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return false;  // removed meanwhile: try again
  const Owner o = read_owner(fd);
  struct stat st {};
  const bool dated = ::fstat(fd, &st) == 0;
  ::close(fd);
  const bool here = o.host == host_name();
  const double age = dated ? std::difftime(std::time(nullptr), st.st_mtime) : 0.0;
  const bool dead_here = o.parsed && here && !alive_here(o.pid);
  const bool silent = o.parsed && age > kStaleSeconds;
  if (dead_here || silent) {
    // Stale: its owner, a process of this host, has ended without removing it. Move it aside
    // under a name of our own and remove it only if it is still the stale one (another
    // process may have taken it over meanwhile: then put it back).
    const std::string aside = path_ + ".stale-" + std::to_string(::getpid());
    if (::rename(path_.c_str(), aside.c_str()) != 0) return false;
    const int fa = ::open(aside.c_str(), O_RDONLY | O_CLOEXEC);
    const Owner moved = fa >= 0 ? read_owner(fa) : Owner{};
    if (fa >= 0) ::close(fa);
    if (moved.token == o.token) {
      ::unlink(aside.c_str());
      note_ += dead_here ? "; removed the stale lock of pid " + o.pid + ", which no longer runs"
                         : "; removed the stale lock of pid " + o.pid + " on host " + o.host + ", not touched for " +
                               std::to_string(static_cast<long long>(age)) + " s";
      return false;
    }
    if (::link(aside.c_str(), path_.c_str()) == 0) ::unlink(aside.c_str());
    return false;
  }
  throw OutputBusy(output + ": another uamc process (pid " + (o.pid.empty() ? "?" : o.pid) + ") is writing this output" +
                   (o.host.empty() ? "" : " on host " + o.host) + "; wait for it to finish, or choose another -o (lock file " +
                   path_ + ", an exclusive lock file: this file system has no flock; if no uamc writes this output, remove it" +
                   (o.parsed && here ? ""
                    : o.parsed       ? ": its owner touches it every " + std::to_string(kHeartbeatSeconds) +
                                     " s; it is stale, and taken over, " + std::to_string(kStaleSeconds) + " s after its last touch"
                                     : "") +
                   ")");
}

void OutputLock::heartbeat() {
  std::unique_lock<std::mutex> lk(mutex_);
  while (!wake_.wait_for(lk, std::chrono::seconds(kHeartbeatSeconds), [this] { return stopping_; }))
    (void)::futimens(fd_, nullptr);  // mtime = now: the owner is alive
}

OutputLock::~OutputLock() {
  if (beat_.joinable()) {
    {
      std::lock_guard<std::mutex> lk(mutex_);
      stopping_ = true;
    }
    wake_.notify_all();
    beat_.join();
  }
  if (fd_ < 0) return;
  // Remove the lock file only while it is still ours: flock mode unlinks it while holding
  // the lock (see the check in take_flock); the exclusive lock file only if it holds our token.
  if (owns_file_ && mode_ == LockMode::flock) {
    struct stat a {}, b {};  // still the file we lock (not one that replaced it)
    if (::fstat(fd_, &a) == 0 && ::stat(path_.c_str(), &b) == 0 && a.st_ino == b.st_ino && a.st_dev == b.st_dev)
      ::unlink(path_.c_str());
  } else if (owns_file_) {
    const int fd = ::open(path_.c_str(), O_RDONLY | O_CLOEXEC);
    const bool ours = fd >= 0 && read_owner(fd).token == token_;
    if (fd >= 0) ::close(fd);
    if (ours) ::unlink(path_.c_str());
  }
  ::close(fd_);
}

// ------------------------------------------------------------------------------- OwnedFile

OwnedFile::OwnedFile(const std::string& path) : path_(path) {
  fd_ = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  struct stat st {};
  if (fd_ < 0 || ::fstat(fd_, &st) != 0) {
    const int err = errno;
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
    throw std::runtime_error(path + ": cannot open the file: " + std::strerror(err));
  }
  dev_ = st.st_dev;
  ino_ = st.st_ino;
}

OwnedFile::~OwnedFile() {
  if (fd_ >= 0) ::close(fd_);
}

OwnedFile::OwnedFile(OwnedFile&& o) noexcept
    : path_(std::move(o.path_)), fd_(std::exchange(o.fd_, -1)), dev_(o.dev_), ino_(o.ino_) {}

OwnedFile& OwnedFile::operator=(OwnedFile&& o) noexcept {
  if (this != &o) {
    if (fd_ >= 0) ::close(fd_);
    path_ = std::move(o.path_);
    fd_ = std::exchange(o.fd_, -1);
    dev_ = o.dev_;
    ino_ = o.ino_;
  }
  return *this;
}

void OwnedFile::require_still_mine(const std::string& what) const {
  if (fd_ < 0) return;
  struct stat st {};
  const bool present = ::stat(path_.c_str(), &st) == 0;
  if (present && st.st_dev == dev_ && st.st_ino == ino_) return;
  // Save this process's file (readable through the descriptor even when unlinked).
  const std::string saved = path_ + ".orphan-" + std::to_string(::getpid());
  bool copied = false;
  const int out = ::open(saved.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (out >= 0) {
    char buf[1 << 16];
    off_t at = 0;
    copied = true;
    for (;;) {
      const ssize_t n = ::pread(fd_, buf, sizeof buf, at);
      if (n < 0) {
        copied = false;
        break;
      }
      if (n == 0) break;
      if (::write(out, buf, static_cast<std::size_t>(n)) != n) {
        copied = false;
        break;
      }
      at += n;
    }
    copied = ::close(out) == 0 && copied;
    if (!copied) ::unlink(saved.c_str());
  }
  throw OutputReplaced(path_ + ": " + (present ? "was replaced by another file" : "was removed") + " while this " + what +
                       " wrote it (another process, or a user, " + (present ? "wrote" : "deleted") +
                       " it; is the output locked? docs/CLUSTER.md): nothing was renamed; " +
                       (copied ? "this " + what + "'s records are saved in " + saved + " (rename it to " + path_ +
                                     " and pass --resume to continue it)"
                               : "this " + what + "'s records could not be saved"));
}

void OwnedFile::rename_to(const std::string& target, const std::string& what) const {
  require_still_mine(what);
  if (::rename(path_.c_str(), target.c_str()) != 0)
    throw std::runtime_error(path_ + ": cannot rename it to " + target + ": " + std::strerror(errno));
}

}  // namespace uamc
