// The root attributes every uamc file carries (docs/FORMAT.md, "Every file has these root
// attributes"). Format-specific root attributes (seed, n_trials, ...) are written by their
// writers with H5File::set_attr.
#pragma once

#include <cstdint>
#include <string>

#include "storage/h5file.h"

namespace uamc::storage {

struct FileHeader {
  std::string format;              // "uamc-trace", "uamc-campaign", "uamc-tune"
  std::int64_t format_version = 1;
  std::string uamc_version;
  std::string git_revision;
  std::string created_utc;         // ISO 8601, e.g. 2024-05-01T12:00:00Z
  std::string command_line;

  /// Fills the version and revision of this build and the current UTC time.
  static FileHeader for_this_build(std::string format, std::string command_line);
};

void write_header(H5File& file, const FileHeader& header);
FileHeader read_header(const H5File& file);

/// The root attributes that say what a file's records are and whether they are all there
/// (seed, trial count, design, shard, `complete`, sequential stopping's outcome, a tuning's
/// evaluation count and best evaluation, ...; the list is kSealedRootAttributes in
/// file_header.cpp and docs/FORMAT.md): their CRC-32, over one "name=value" line each in
/// that order for those present, is the int64 root attribute `attrs_crc32`. Writers call
/// seal_root_attributes after changing any of them (the first call creates `attrs_crc32`,
/// later ones rewrite it in place: nothing allocated); timings and thread counts are not
/// sealed. The text the CRC covers is what root_attributes_text returns.
void seal_root_attributes(H5File& file);
/// False when the file has `attrs_crc32` and it does not match (true for files without it).
bool root_attributes_intact(const H5File& file);
std::string root_attributes_text(const H5File& file);

/// Current time in UTC as ISO 8601 with seconds ("YYYY-MM-DDTHH:MM:SSZ").
std::string utc_now_iso8601();

}  // namespace uamc::storage
