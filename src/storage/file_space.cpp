// A full disk must not damage a file: HDF5 writes a flush's metadata entry by entry, those
// in place (an object header pointing at a new chunk) succeed, those past the end of the file
// fail with ENOSPC, and the file on disk then references what was never written. So before
// HDF5 writes anything (a flush, a close), the file's blocks up to its end of allocation are
// reserved with fallocate(2) (FALLOC_FL_KEEP_SIZE: the size does not change); every byte the
// flush writes lies below that end, because HDF5 allocates file space when objects grow, not
// when it flushes them. If the reservation fails, nothing is written: the flush fails with
// the system's message, and a file that must be closed is closed with its writes disabled,
// so that it stays as its last completed flush left it.
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "storage/hdf5_detail.h"

namespace uamc::storage::detail {

namespace {

int vfd_descriptor(hid_t id) {
  void* handle = nullptr;
  if (H5Fget_vfd_handle(id, H5P_DEFAULT, &handle) < 0 || handle == nullptr) {
    H5Eclear2(H5E_DEFAULT);
    return -1;
  }
  return *static_cast<int*>(handle);
}

bool writable(hid_t id) {
  unsigned intent = 0;
  if (H5Fget_intent(id, &intent) < 0) {
    H5Eclear2(H5E_DEFAULT);
    return false;
  }
  return (intent & H5F_ACC_RDWR) != 0;
}

}  // namespace

int reserve_allocation(hid_t id) {
  if (!writable(id)) return 0;
  haddr_t eoa = 0;
  if (H5Fget_eoa(id, &eoa) < 0) {
    H5Eclear2(H5E_DEFAULT);
    return 0;
  }
  const int fd = vfd_descriptor(id);
  struct stat st {};
  if (fd < 0 || ::fstat(fd, &st) != 0) return 0;
  const auto size = static_cast<haddr_t>(st.st_size);
  if (eoa <= size) return 0;
  if (::fallocate(fd, FALLOC_FL_KEEP_SIZE, static_cast<off_t>(size), static_cast<off_t>(eoa - size)) == 0) return 0;
  const int err = errno;
  // A file system without fallocate (NFS before 4.2, some Lustre and FUSE mounts): nothing to
  // reserve with; HDF5 writes as it would (docs/CLUSTER.md).
  if (err == EOPNOTSUPP || err == ENOSYS || err == EINVAL) return 0;
  return err;
}

void disable_writes(hid_t id) {
  const int fd = vfd_descriptor(id);
  if (fd < 0) return;
  // The same file, read-only, under the descriptor HDF5 writes to: its writes fail (EBADF).
  const std::string self = "/proc/self/fd/" + std::to_string(fd);
  const int ro = ::open(self.c_str(), O_RDONLY | O_CLOEXEC);
  if (ro < 0) return;
  (void)::dup2(ro, fd);
  ::close(ro);
}

void release_file(hid_t id) {
  if (id < 0) return;
  init_thread();
  // The last reference: closing writes the dirty metadata; only if all of it has room.
  if (H5Iget_ref(id) == 1 && reserve_allocation(id) != 0) disable_writes(id);
  H5Idec_ref(id);
  H5Eclear2(H5E_DEFAULT);
}

}  // namespace uamc::storage::detail
