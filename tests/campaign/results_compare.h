// Bitwise comparison of two campaign result files: every trial record (status, outcome,
// failure time, every parameter and metric column) and the /timeseries group (trial_index,
// t and every signal). Used by test_merge and by the MPI test's results tool.
#pragma once

#include <algorithm>
#include <cstring>
#include <string>
#include <vector>

#include "storage/h5file.h"
#include "storage/trial_table.h"

namespace uamc::testing {

inline bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
}

/// Differences between the results of two campaign files (empty: identical records).
inline std::vector<std::string> compare_results(const std::string& a_path, const std::string& b_path) {
  std::vector<std::string> d;
  storage::H5File fa = storage::H5File::open_ro(a_path), fb = storage::H5File::open_ro(b_path);
  for (const char* attr : {"seed", "n_trials", "complete", "shard_count"})
    if (fa.get_attr_int64("/", attr) != fb.get_attr_int64("/", attr)) d.push_back(std::string("root attribute ") + attr);
  if (fa.read_string("/campaign_resolved") != fb.read_string("/campaign_resolved")) d.push_back("/campaign_resolved");
  const storage::TrialTable ta = storage::TrialTable::open(fa, "/trials"), tb = storage::TrialTable::open(fb, "/trials");
  if (ta.status() != tb.status()) d.push_back("/trials/status");
  if (ta.read_outcome() != tb.read_outcome()) d.push_back("/trials/outcome");
  if (!same_bits(ta.read_failure_time(), tb.read_failure_time())) d.push_back("/trials/failure_time");
  if (ta.param_names() != tb.param_names() || ta.metric_names() != tb.metric_names()) {
    d.push_back("/trials columns");
    return d;
  }
  for (const auto& n : ta.param_names())
    if (!same_bits(ta.read_param(n), tb.read_param(n))) d.push_back("/trials/params/" + n);
  for (const auto& n : ta.metric_names())
    if (!same_bits(ta.read_metric(n), tb.read_metric(n))) d.push_back("/trials/metrics/" + n);
  if (fa.has("/timeseries") != fb.has("/timeseries")) {
    d.push_back("/timeseries");
    return d;
  }
  if (fa.has("/timeseries")) {
    const auto na = fa.list("/timeseries"), nb = fb.list("/timeseries");
    if (na != nb) d.push_back("/timeseries members");
    for (const auto& n : na) {
      const std::string p = "/timeseries/" + n;
      if (n == "trial_index") {
        if (fa.read_array_int64(p).data != fb.read_array_int64(p).data) d.push_back(p);
      } else if (fb.has(p)) {
        const auto xa = fa.read_array_double(p), xb = fb.read_array_double(p);
        if (xa.dims != xb.dims || !same_bits(xa.data, xb.data)) d.push_back(p);
      }
    }
  }
  return d;
}

/// Differences between every dataset below `group` of two files, recursively (numbers bit
/// for bit, strings exactly), except datasets named in `skip` (e.g. wall times).
inline void compare_tree(const storage::H5File& fa, const storage::H5File& fb, const std::string& group,
                         const std::vector<std::string>& skip, std::vector<std::string>& d) {
  const auto na = fa.list(group), nb = fb.list(group);
  if (na != nb) d.push_back(group + " members");
  for (const auto& n : na) {
    const std::string p = (group == "/" ? "" : group) + "/" + n;
    if (!fb.has(p) || std::find(skip.begin(), skip.end(), n) != skip.end()) continue;
    if (fa.is_group(p)) {
      compare_tree(fa, fb, p, skip, d);
      continue;
    }
    try {
      const auto xa = fa.read_array_double(p), xb = fb.read_array_double(p);
      if (xa.dims != xb.dims || !same_bits(xa.data, xb.data)) d.push_back(p);
    } catch (const storage::StorageError&) {
      if (fa.read_string(p) != fb.read_string(p)) d.push_back(p);
    }
  }
}

}  // namespace uamc::testing
