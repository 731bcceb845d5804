/* LD_PRELOAD shim for the fault tests: flock(2) fails with ENOSYS, as on a Lustre file
 * system mounted with `noflock` (HDF5's own file lock fails the same way). */
#include <errno.h>

int flock(int fd, int operation) {
  (void)fd;
  (void)operation;
  errno = ENOSYS;
  return -1;
}
