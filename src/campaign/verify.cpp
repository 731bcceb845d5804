#include "campaign/verify.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>

#include "campaign/result_file.h"
#include "common/random.h"
#include "sim/metrics.h"
#include "storage/checksum.h"
#include "storage/trial_table.h"

namespace uamc {

namespace {

constexpr double kSubsteps = 8;       // the reference's plant steps per physics.dt
constexpr double kMaxSubsteps = 64;   // physics.substeps' range (config/schema_table.cpp)
constexpr double kFloorFraction = 1e-3;

/// CRC-32 over every dataset of a verification group, in a fixed order.
std::uint32_t group_crc(const Verification& v) {
  std::uint32_t c = 0;
  c = storage::crc32(v.trials.data(), v.trials.size() * sizeof(std::int64_t), c);
  c = storage::crc32(v.by.data(), v.by.size() * sizeof(std::int8_t), c);
  c = storage::crc32(v.outcome.data(), v.outcome.size() * sizeof(std::int32_t), c);
  c = storage::crc32(v.failure_time_gap.data(), v.failure_time_gap.size() * sizeof(double), c);
  for (std::size_t m = 0; m < v.metric_names.size(); ++m) {
    c = storage::crc32(v.reference_values[m].data(), v.reference_values[m].size() * sizeof(double), c);
    c = storage::crc32(v.disagreement[m].data(), v.disagreement[m].size() * sizeof(double), c);
  }
  return c;
}

Verification read_group(const storage::H5File& f, const std::string& g) {
  Verification v;
  v.reference = f.get_attr_string(g, "reference");
  v.metric = f.get_attr_string(g, "metric");
  v.trials = f.read_array_int64(g + "/trial_index").data;
  v.by = f.read_array_int8(g + "/selected_by").data;
  v.outcome = f.read_array_int32(g + "/outcome").data;
  v.failure_time_gap = f.read_array_double(g + "/failure_time_gap").data;
  for (const MetricDef& d : kMetricDefs) {
    if (!f.has(g + "/reference/" + d.name)) continue;
    v.metric_names.push_back(d.name);
    v.reference_values.push_back(f.read_array_double(g + "/reference/" + d.name).data);
    v.disagreement.push_back(f.read_array_double(g + "/disagreement/" + d.name).data);
  }
  v.outcome_mismatches = f.get_attr_int64(g, "outcome_mismatches");
  return v;
}

}  // namespace

void reference_integration(Scenario& s) {
  const bool rk4 = resolved_integrator(s) == Integrator::kRk4;
  s.physics.substeps = std::min(kMaxSubsteps, kSubsteps * (rk4 ? s.physics.substeps : 1.0));
  s.physics.integrator = Integrator::kRk4;
}

std::string reference_integration_text() {
  return "physics.integrator: rk4 with physics.substeps: 8 (8 x the scenario's own with rk4, at most 64): RK4 at "
         "physics.dt / 8 on the scenario's sample grid";
}

double verify_disagreement(double value, double reference, double floor) {
  if (value == reference) return 0.0;
  if (!std::isfinite(value) || !std::isfinite(reference)) return std::numeric_limits<double>::infinity();
  return std::abs(value - reference) / std::max(std::abs(reference), floor);
}

VerifySelection select_for_verification(const std::vector<double>& metric, const std::vector<std::uint8_t>& done,
                                        const std::vector<std::int32_t>& outcome, std::int64_t k, std::uint64_t seed) {
  std::vector<std::int64_t> candidates;
  for (std::size_t i = 0; i < metric.size(); ++i)
    if (done[i] && outcome[i] == 0 && !std::isnan(metric[i])) candidates.push_back(static_cast<std::int64_t>(i));
  std::stable_sort(candidates.begin(), candidates.end(), [&](std::int64_t a, std::int64_t b) { return metric[a] > metric[b]; });
  VerifySelection s;
  const std::size_t kk = static_cast<std::size_t>(std::max<std::int64_t>(k, 0));
  const std::size_t top = std::min<std::size_t>(kk, candidates.size());
  s.trials.assign(candidates.begin(), candidates.begin() + static_cast<std::ptrdiff_t>(top));
  s.by.assign(top, 0);
  // Every other done trial, ordered by a random key that is a pure function of (seed, trial): the first k.
  std::vector<std::int64_t> rest;
  for (std::size_t i = 0; i < metric.size(); ++i)
    if (done[i] && std::find(s.trials.begin(), s.trials.end(), static_cast<std::int64_t>(i)) == s.trials.end() &&
        !(outcome[i] == 0 && std::isnan(metric[i])))
      rest.push_back(static_cast<std::int64_t>(i));
  const auto key = [seed](std::int64_t i) {
    return random_bits(seed, static_cast<std::uint64_t>(i), 0, static_cast<std::uint32_t>(RandomStream::kVerifySelection));
  };
  std::sort(rest.begin(), rest.end(), [&](std::int64_t a, std::int64_t b) { return key(a) < key(b) || (key(a) == key(b) && a < b); });
  rest.resize(std::min<std::size_t>(rest.size(), kk));
  std::sort(rest.begin(), rest.end());
  for (const std::int64_t i : rest) {
    s.trials.push_back(i);
    s.by.push_back(1);
  }
  return s;
}

std::string verify_group(const std::string& trials_group) {
  const std::size_t slash = trials_group.rfind('/');
  return (slash == 0 || slash == std::string::npos ? std::string() : trials_group.substr(0, slash)) + "/verify";
}

bool verify_campaign(storage::H5File& f, const Campaign& c, const VerifyOptions& o, int threads,
                     const std::atomic<bool>* cancel) {
  if (o.k <= 0) return true;
  for (std::int64_t ctrl = 0; ctrl < c.n_controllers(); ++ctrl) {
    const std::string tg = c.trials_group(ctrl), g = verify_group(tg);
    const storage::TrialTable table = storage::TrialTable::open(f, tg);
    const std::vector<std::int32_t> oc = table.read_outcome();
    const std::vector<double> ft = table.read_failure_time();
    const VerifySelection sel = select_for_verification(table.read_metric(o.metric), table.status(), oc, o.k, c.seed);
    std::vector<std::int64_t> jobs, row_of(static_cast<std::size_t>(c.n_trials), -1);
    for (std::size_t r = 0; r < sel.trials.size(); ++r) {
      jobs.push_back(c.job_of(sel.trials[r], ctrl));
      row_of[static_cast<std::size_t>(sel.trials[r])] = static_cast<std::int64_t>(r);
    }
    const std::size_t n = jobs.size();
    std::vector<TrialResult> ref(n);
    std::size_t flown = 0;
    const RecordSink sink = [&](TrialRecord&& rec) {
      ref[static_cast<std::size_t>(row_of[static_cast<std::size_t>(c.job_trial(rec.index))])] = std::move(rec.result);
      ++flown;
    };
    // In this process (under mpirun: rank 0's threads), so the change needs no payload.
    execute({}, c, jobs, threads, [](std::int64_t) { return false; }, sink, cancel, {reference_integration, ""});
    if (flown != n) return false;

    Verification v;
    v.reference = reference_integration_text();
    v.metric = o.metric;
    v.trials = sel.trials;
    v.by = sel.by;
    std::vector<char> both_failed(n, 0);
    for (std::size_t r = 0; r < n; ++r) {
      const std::size_t t = static_cast<std::size_t>(sel.trials[r]);
      v.outcome.push_back(static_cast<std::int32_t>(ref[r].outcome.code));
      v.outcome_mismatches += v.outcome.back() != oc[t];
      both_failed[r] = v.outcome.back() == oc[t] && oc[t] != 0;
      v.failure_time_gap.push_back(both_failed[r] ? std::abs(ft[t] - ref[r].outcome.time) : std::numeric_limits<double>::quiet_NaN());
    }
    for (int m = 0; m < kNumMetrics; ++m) {
      const std::vector<double> mine = table.read_metric(kMetricDefs[m].name);
      std::vector<double> rv(n), dv(n);
      double largest = 0;
      for (std::size_t r = 0; r < n; ++r) {
        rv[r] = ref[r].metrics[m];
        if (std::isfinite(rv[r]) && !both_failed[r]) largest = std::max(largest, std::abs(rv[r]));
      }
      // A fraction of the run (unit "1": saturation and bound fractions, the a_outside_bounds
      // flag) is compared in units of the whole run: its floor is 1.
      const bool fraction = std::string(kMetricDefs[m].unit) == "1";
      const double floor = fraction ? 1.0 : std::max(kFloorFraction * largest, std::numeric_limits<double>::min());
      for (std::size_t r = 0; r < n; ++r) {
        const std::size_t t = static_cast<std::size_t>(sel.trials[r]);
        dv[r] = v.outcome[r] != oc[t] ? std::numeric_limits<double>::infinity()
                : both_failed[r]      ? std::numeric_limits<double>::quiet_NaN()
                                      : verify_disagreement(mine[t], rv[r], floor);
      }
      v.metric_names.push_back(kMetricDefs[m].name);
      v.reference_values.push_back(std::move(rv));
      v.disagreement.push_back(std::move(dv));
    }

    if (f.has(g)) f.remove(g);  // a verification an interrupted run left: redone whole
    f.create_group(g + "/reference");
    f.create_group(g + "/disagreement");
    f.write_array<std::int64_t>(g + "/trial_index", v.trials, {"1", "verified trials", "", ""});
    f.write_array<std::int8_t>(g + "/selected_by", v.by, {"1", "0: among the largest values of the metric, 1: at random", "", ""});
    f.write_array<std::int32_t>(g + "/outcome", v.outcome, {"1", "outcome code under the reference integration", "", ""});
    f.write_array<double>(g + "/failure_time_gap", v.failure_time_gap,
                          {"s", "|failure_time - the reference's| where both failed with the same outcome, else NaN", "", ""});
    for (int m = 0; m < kNumMetrics; ++m) {
      const MetricDef& d = kMetricDefs[m];
      f.write_array<double>(g + "/reference/" + d.name, v.reference_values[m], {d.unit, d.description, "", ""});
      f.write_array<double>(g + "/disagreement/" + d.name, v.disagreement[m],
                            {"1", "|value - reference| / max(|reference|, floor): floor 1e-3 max |reference| (1 for a fraction of the run); inf: the outcome differs", "", ""});
    }
    f.set_attr(g, "reference", v.reference);
    f.set_attr(g, "metric", v.metric);
    f.set_attr(g, "k", o.k);
    f.set_attr(g, "outcome_mismatches", v.outcome_mismatches);
    f.set_attr(g, "verify_crc32", static_cast<std::int64_t>(group_crc(v)));
  }
  return true;
}

double Verification::max_disagreement(const std::string& metric) const {
  for (std::size_t m = 0; m < metric_names.size(); ++m)
    if (metric_names[m] == metric) {
      double e = 0;
      for (const double d : disagreement[m])
        if (!std::isnan(d)) e = std::max(e, d);  // NaN: failed under both, compared by failure time
      return e;
    }
  return std::numeric_limits<double>::quiet_NaN();
}

bool verification_intact(const storage::H5File& f, const std::string& group) {
  try {
    const Verification v = read_group(f, group);
    return f.get_attr_int64(group, "verify_crc32") == static_cast<std::int64_t>(group_crc(v));
  } catch (const std::exception&) {
    return false;
  }
}

std::optional<Verification> read_verification(const storage::H5File& f, const std::string& trials_group) {
  const std::string g = verify_group(trials_group);
  if (!f.has(g)) return std::nullopt;
  if (!verification_intact(f, g))
    throw DamagedFile(f.path() + ": damaged records (their checksums do not match: the file was changed after uamc wrote it): the verification " + g);
  return read_group(f, g);
}

std::vector<std::string> verification_lines(const Verification& v) {
  std::int64_t top = 0;
  for (const std::int8_t b : v.by) top += b == 0;
  std::vector<std::string> out;
  std::ostringstream os;
  os.precision(3);
  os << "verified " << v.trials.size() << " trials (" << top << " with the largest " << v.metric << ", "
     << v.trials.size() - static_cast<std::size_t>(top) << " at random) under " << v.reference << "; outcome differs in "
     << v.outcome_mismatches;
  std::int64_t failed = 0;
  double gap = 0;
  for (const double g : v.failure_time_gap)
    if (!std::isnan(g)) ++failed, gap = std::max(gap, g);
  if (failed > 0) os << "; " << failed << " failed under both, failure times up to " << gap << " s apart";
  out.push_back(os.str());
  const auto worst = [&](std::size_t m) {
    std::size_t r = 0;
    for (std::size_t j = 1; j < v.disagreement[m].size(); ++j)
      if (std::isnan(v.disagreement[m][r]) || v.disagreement[m][j] > v.disagreement[m][r]) r = j;
    return r;
  };
  const auto line = [&](std::size_t m) {
    std::ostringstream l;
    l.precision(3);
    if (v.trials.empty()) return std::string();
    const std::size_t r = worst(m);
    l << v.metric_names[m] << " " << v.disagreement[m][r] << " (trial " << v.trials[r] << ")";
    return l.str();
  };
  std::vector<std::size_t> order(v.metric_names.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return v.max_disagreement(v.metric_names[a]) > v.max_disagreement(v.metric_names[b]);
  });
  std::string head;
  for (std::size_t m = 0; m < v.metric_names.size(); ++m)
    if (v.metric_names[m] == v.metric) head = line(m);
  if (v.trials.empty()) return out;
  out.push_back("largest disagreement of " + head);
  std::string rest;
  for (std::size_t i = 0; i < std::min<std::size_t>(3, order.size()); ++i) rest += (i ? ", " : "") + line(order[i]);
  out.push_back("largest of any metric: " + rest);
  return out;
}

std::vector<std::string> verification_summary(const std::string& path, const Campaign& c) {
  const storage::H5File f = storage::H5File::open_ro(path);
  std::vector<std::string> out;
  for (std::int64_t k = 0; k < c.n_controllers(); ++k) {
    const std::optional<Verification> v = read_verification(f, c.trials_group(k));
    if (!v) continue;
    for (const std::string& l : verification_lines(*v))
      out.push_back((c.controllers.empty() ? "" : c.controllers[static_cast<std::size_t>(k)].name + ": ") + l);
  }
  return out;
}

}  // namespace uamc
