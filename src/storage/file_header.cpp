#include "storage/file_header.h"

#include <ctime>
#include <string_view>

#include "common/version.h"
#include "storage/checksum.h"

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

namespace {

enum class AttrKind { kInt, kString, kStrings };
struct SealedAttr {
  std::string_view name;
  AttrKind kind;
};

// Campaign files (docs/FORMAT.md) and tuning files; a name absent from a file is skipped.
constexpr SealedAttr kSealedRootAttributes[] = {
    {"format", AttrKind::kString},           {"format_version", AttrKind::kInt},
    {"seed", AttrKind::kInt},                {"n_trials", AttrKind::kInt},
    {"trials_setting", AttrKind::kInt},      {"design", AttrKind::kString},
    {"sampling_algorithm_version", AttrKind::kInt}, {"shard_index", AttrKind::kInt},
    {"shard_count", AttrKind::kInt},         {"saltelli_n_base", AttrKind::kInt},
    {"saltelli_k", AttrKind::kInt},          {"controllers", AttrKind::kStrings},
    {"merged_shards", AttrKind::kInt},       {"complete", AttrKind::kInt},
    {"until", AttrKind::kStrings},           {"until_check_every", AttrKind::kInt},
    {"until_min_trials", AttrKind::kInt},    {"until_max_trials", AttrKind::kInt},
    {"until_stopped_at", AttrKind::kInt},    {"until_met", AttrKind::kInt},
    {"until_values", AttrKind::kStrings},    {"algorithm", AttrKind::kString},
    {"n_free", AttrKind::kInt},              {"evaluation_trials", AttrKind::kInt},
    {"evaluation_seed", AttrKind::kInt},     {"heldout_trials", AttrKind::kInt},
    {"heldout_seed", AttrKind::kInt},        {"n_evaluations", AttrKind::kInt},
    {"best_evaluation", AttrKind::kInt},     {"stop_reason", AttrKind::kString},
    {"best_gain_names", AttrKind::kStrings},
};

constexpr const char* kSealAttr = "attrs_crc32";

}  // namespace

std::string root_attributes_text(const H5File& file) {
  std::string text;
  for (const auto& a : kSealedRootAttributes) {
    const std::string name(a.name);
    if (!file.has_attr("/", name)) continue;
    text += name + "=";
    switch (a.kind) {
      case AttrKind::kInt: text += std::to_string(file.get_attr_int64("/", name)); break;
      case AttrKind::kString: text += file.get_attr_string("/", name); break;
      case AttrKind::kStrings: {
        bool first = true;
        for (const auto& v : file.get_attr_strings("/", name)) {
          text += (first ? "" : "\x1f") + v;
          first = false;
        }
        break;
      }
    }
    text += "\n";
  }
  return text;
}

void seal_root_attributes(H5File& file) {
  const std::string text = root_attributes_text(file);
  file.set_attr("/", kSealAttr, static_cast<std::int64_t>(crc32(text.data(), text.size())));
}

bool root_attributes_intact(const H5File& file) {
  if (!file.has_attr("/", kSealAttr)) return true;
  const std::string text = root_attributes_text(file);
  return file.get_attr_int64("/", kSealAttr) == static_cast<std::int64_t>(crc32(text.data(), text.size()));
}

}  // namespace uamc::storage
