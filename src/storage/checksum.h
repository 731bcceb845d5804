// CRC-32 (the zlib/PNG polynomial) of stored records: every trial row (trial_table.h), every
// stored text (H5File::write_string) and every campaign time-series row carry one, so that a
// byte changed after uamc wrote it is found when the file is read back (resume, merge,
// check, report) instead of flowing into a result.
#pragma once

#include <cstddef>
#include <cstdint>

namespace uamc::storage {

/// CRC-32 of `n` bytes, continuing from `crc` (0 to start).
std::uint32_t crc32(const void* data, std::size_t n, std::uint32_t crc = 0);

}  // namespace uamc::storage
