#include "storage/file_header.h"

#include <ctime>

#include "common/version.h"

namespace uamc::storage {

std::string utc_now_iso8601() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

FileHeader FileHeader::for_this_build(std::string format, std::string command_line) {
  FileHeader h;
  h.format = std::move(format);
  h.uamc_version = kVersion;
  h.git_revision = kGitRevision;
  h.created_utc = utc_now_iso8601();
  h.command_line = std::move(command_line);
  return h;
}

void write_header(H5File& file, const FileHeader& h) {
  file.set_attr("/", "format", h.format);
  file.set_attr("/", "format_version", h.format_version);
  file.set_attr("/", "uamc_version", h.uamc_version);
  file.set_attr("/", "git_revision", h.git_revision);
  file.set_attr("/", "created_utc", h.created_utc);
  file.set_attr("/", "command_line", h.command_line);
}

FileHeader read_header(const H5File& file) {
  FileHeader h;
  h.format = file.get_attr_string("/", "format");
  h.format_version = file.get_attr_int64("/", "format_version");
  h.uamc_version = file.get_attr_string("/", "uamc_version");
  h.git_revision = file.get_attr_string("/", "git_revision");
  h.created_utc = file.get_attr_string("/", "created_utc");
  h.command_line = file.get_attr_string("/", "command_line");
  return h;
}

}  // namespace uamc::storage
