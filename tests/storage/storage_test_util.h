// Helpers shared by the storage tests.
#pragma once

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

namespace uamc::storage::test {

/// The test files' directory, one per process, removed when the process exits normally
/// (forked children leave with _exit and do not remove it) unless UAMC_KEEP_TEST_FILES is set.
inline const std::filesystem::path& temp_dir() {
  struct Dir {
    std::filesystem::path path = std::filesystem::temp_directory_path() /
                                 (std::string("uamc_storage_test_") + std::to_string(::getpid()));
    Dir() { std::filesystem::create_directories(path); }
    ~Dir() {
      std::error_code ec;
      if (!std::getenv("UAMC_KEEP_TEST_FILES")) std::filesystem::remove_all(path, ec);
    }
  };
  static Dir dir;
  return dir.path;
}

/// A fresh path in the temporary directory, unique per process and name; removed first.
inline std::string temp_file(const std::string& name) {
  const auto& dir = temp_dir();
  const auto p = dir / (name + ".h5");
  std::filesystem::remove(p);
  return p.string();
}

inline std::vector<char> file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::vector<char>(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

inline bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

/// Runs `h5dump -H` on a file; returns its exit status and output (empty when h5dump is
/// not installed: then status is 0).
inline int h5dump_header(const std::string& path, std::string& out) {
#ifdef UAMC_H5DUMP
  const std::string cmd = std::string(UAMC_H5DUMP) + " -H '" + path + "' 2>&1";
  FILE* p = ::popen(cmd.c_str(), "r");
  if (!p) return -1;
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
  return ::pclose(p);
#else
  (void)path;
  out.clear();
  return 0;
#endif
}

}  // namespace uamc::storage::test
