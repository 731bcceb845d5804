#include "campaign/output_file.h"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <sstream>

#include "common/error.h"
#include "common/version.h"
#include "config/yaml_reader.h"

namespace uamc {

namespace fs = std::filesystem;

AtomicOutput::AtomicOutput(std::string target, bool overwrite) : target_(std::move(target)) {
  if (!overwrite && fs::exists(target_))
    throw InputError(InputProblem{{target_, 0, 0}, "", "",
                                  "output file exists; pass --overwrite to replace it (nothing was written)"});
  const fs::path p(target_);
  if (p.has_parent_path()) fs::create_directories(p.parent_path());  // like `mkdir -p`
  // Appended piece by piece: g++ 12 -O3 reports a false -Wrestrict for "." + std::string.
  std::string name = ".";
  name += p.filename().string();
  name += ".partial-";
  name += std::to_string(::getpid());
  temp_ = (p.parent_path() / name).string();
  std::error_code ec;
  fs::remove(temp_, ec);
}

AtomicOutput::~AtomicOutput() {
  if (!committed_) {
    std::error_code ec;
    fs::remove(temp_, ec);
  }
}

void AtomicOutput::rethrow(const storage::StorageError& e) const {
  throw storage::StorageError(std::string(e.what()) + " (the temporary file of " + target_ + "; nothing was written under that name)",
                              "", "", e.chain());
}

void AtomicOutput::commit() {
  fs::rename(temp_, target_);
  committed_ = true;
}

std::string in_progress_path(const std::string& output) { return output + ".part"; }

void require_openable(const std::string& path) {
  std::error_code ec;
  if (fs::is_regular_file(path, ec) && fs::file_size(path, ec) == 0 && !ec)
    throw std::runtime_error(path + ": is empty (0 bytes), not a uamc file: nothing to resume (the file is left as it is); "
                                    "start over with --overwrite");
  (void)storage::H5File::open_ro(path);  // a damaged file: StorageError naming it; nothing written
}

void create_whole(const std::string& path, const std::function<void(storage::H5File&)>& layout) {
  const fs::path p(path);
  std::string name = ".";
  name += p.filename().string();
  name += ".creating-";
  name += std::to_string(::getpid());
  const std::string tmp = (p.parent_path() / name).string();
  try {
    storage::H5File f = storage::H5File::create(tmp, true);
    layout(f);
    f.close();
    fs::rename(tmp, path);
  } catch (...) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw;
  }
}

namespace {

bool same_file(const fs::path& a, const fs::path& b) {
  std::error_code ec;
  if (fs::exists(a, ec) && fs::exists(b, ec)) return fs::equivalent(a, b, ec);
  const fs::path ca = fs::weakly_canonical(a, ec), cb = fs::weakly_canonical(b, ec);
  return !ec && ca == cb;
}

}  // namespace

void check_output_path(const std::string& output, const std::vector<std::string>& inputs, const std::string& option,
                       bool folder) {
  auto refuse = [&](const std::string& why) { return InputError(InputProblem{{option, 0, 0}, "", output, why}); };
  if (output.empty())
    throw InputError(InputProblem{{option, 0, 0}, "", "", std::string("expected a ") + (folder ? "folder" : "file") + " path, got an empty one"});
  std::error_code ec;
  if (!folder && fs::is_directory(output, ec)) throw refuse("is a folder; expected the path of a file to write");
  if (folder && fs::exists(output, ec) && !fs::is_directory(output, ec))
    throw refuse("is a file; the report is written as a folder (index.html, summary.json): choose a folder");
  // The nearest existing ancestor must be a folder (mkdir -p creates the rest).
  for (fs::path p = fs::path(output).parent_path(); !p.empty(); p = p.parent_path()) {
    if (!fs::exists(p, ec)) {
      if (p == p.parent_path()) break;
      continue;
    }
    if (!fs::is_directory(p, ec)) throw refuse("its folder " + p.string() + " is a file, not a folder");
    break;
  }
  for (const auto& in : inputs)
    if (!in.empty() && (same_file(output, in) || same_file(in_progress_path(output), in)))
      throw refuse("is the input file " + in + ", which the command reads; choose another output (refused even with --overwrite)");
}

OutputFile choose_output_file(const std::string& output, bool overwrite, bool resume, const std::string& what, bool lock_output,
                              bool lock_held) {
  const std::string part = in_progress_path(output);
  if (fs::path(output).has_parent_path()) fs::create_directories(fs::path(output).parent_path());
  std::unique_ptr<OutputLock> lock;
  if (!lock_held) {
    lock = std::make_unique<OutputLock>(output, lock_output);
    if (!lock->note().empty()) std::cerr << "uamc: note: " << lock->note() << '\n';
  }
  const bool final_exists = fs::exists(output), part_exists = fs::exists(part);
  if (resume && overwrite)
    throw InputError(InputProblem{{output, 0, 0}, "", "", "--resume and --overwrite exclude each other"});
  if (!resume && !overwrite && final_exists)
    throw InputError(InputProblem{{output, 0, 0}, "", "", "output file exists; pass --overwrite to replace it or --resume to complete it"});
  if (!resume && !overwrite && part_exists)
    throw InputError(InputProblem{{part, 0, 0}, "", "",
                                  "an interrupted " + what + " of this output exists; pass --resume to complete it or --overwrite to start over"});
  if (resume && (part_exists || final_exists)) return {part_exists ? part : output, false, std::move(lock)};
  if (overwrite) {
    std::error_code ec;
    fs::remove(part, ec);
  }
  return {part, true, std::move(lock)};
}

std::string command_line() {
  // The kernel's copy of this process's arguments (NUL-separated), so that no global has to
  // be set by main(): a test binary records its own command line the same way.
  std::ifstream in("/proc/self/cmdline", std::ios::binary);
  std::string raw((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  while (!raw.empty() && raw.back() == '\0') raw.pop_back();
  for (char& ch : raw)
    if (ch == '\0') ch = ' ';
  return raw;
}

void write_file_header(storage::H5File& f, const std::string& format, const std::string& cmd) {
  f.set_attr("/", "format", format);
  f.set_attr("/", "format_version", std::int64_t{1});
  f.set_attr("/", "uamc_version", kVersion);
  f.set_attr("/", "git_revision", kGitRevision);
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  f.set_attr("/", "created_utc", std::string(buf));
  f.set_attr("/", "command_line", cmd);
}

std::string read_text_file(const std::string& path) { return read_input_file(path); }

}  // namespace uamc
