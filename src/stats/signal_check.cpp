#include "stats/signal_check.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <sstream>
#include <tuple>

#include "stats/signal_gate.h"
#include "storage/h5file.h"
#include "storage/trial_table.h"

namespace uamc {

namespace {

/// The series of one /timeseries group. A campaign group holds (K, S[, k]) arrays, one row
/// per stored trial; a trace group (n[, k]) arrays, read as one row.
class StoredSeries {
 public:
  StoredSeries(const storage::H5File& f, std::string group, bool rows) : f_(f), group_(std::move(group)), rows_(rows) {
    for (const auto& n : f_.list(group_))
      if (n != "t" && n != "trial_index" && n != "row_crc" && f_.is_dataset(group_ + "/" + n)) names_.push_back(n);
    t_ = f_.read_array_double(group_ + "/t").data;
  }

  const std::vector<double>& t() const { return t_; }

  /// Checks the gate's signal and component against what is stored; a problem otherwise.
  void validate(const SignalGate& g) const {
    auto problem = [&](const std::string& what) { return InputError(InputProblem{{"--signal", 0, 0}, g.signal_text(), g.text, what}); };
    if (g.signal == "tilt") {
      if (!has("rpy") && !has("quat"))
        throw problem("tilt is derived from the stored rpy or quat series, and this file stores neither (add rpy to "
                      "timeseries.signals, docs/CAMPAIGN.md)");
      if (g.component >= 0) throw problem("tilt is a scalar; write it without an index");
      return;
    }
    if (!has(g.signal)) {
      std::vector<std::string> all = names_;
      if (has("rpy") || has("quat")) all.push_back("tilt");
      const std::string s = closest_match(g.signal, all);
      throw problem("a stored signal: one of " + join(all) + (s.empty() ? "" : "; did you mean '" + s + "'?"));
    }
    const std::size_t k = width(g.signal);
    if (k > 1 && g.component < 0) throw problem("an index: " + g.signal + " has " + std::to_string(k) + " components, e.g. " + g.signal + "[0]");
    if (k == 1 && g.component >= 0) throw problem(g.signal + " is a scalar; write it without an index");
    if (g.component >= static_cast<int>(k))
      throw problem("an index 0.." + std::to_string(k - 1) + " (" + g.signal + " has " + std::to_string(k) + " components)");
  }

  /// The samples of the gate's signal (component) in stored row `row`.
  std::vector<double> samples(const SignalGate& g, std::int64_t row) const {
    if (g.signal == "tilt") {
      // tilt = acos(R_WB[2][2]) as tilt_angle (common/math.h): R[2][2] = cos(roll) cos(pitch)
      // for 3-2-1 angles, 1 - 2 (x^2 + y^2) for the unit quaternion (w, x, y, z).
      const bool rpy = has("rpy");
      const auto& a = array(rpy ? "rpy" : "quat");
      const std::size_t k = width(rpy ? "rpy" : "quat");
      std::vector<double> y(t_.size());
      for (std::size_t s = 0; s < y.size(); ++s) {
        const double* v = &a.data[(static_cast<std::size_t>(row) * t_.size() + s) * k];
        const double r22 = rpy ? std::cos(v[0]) * std::cos(v[1]) : 1.0 - 2.0 * (v[1] * v[1] + v[2] * v[2]);
        y[s] = std::acos(std::clamp(r22, -1.0, 1.0));
        if (!std::isfinite(v[0])) y[s] = v[0];  // NaN after a failure stays NaN
      }
      return y;
    }
    const auto& a = array(g.signal);
    const std::size_t k = width(g.signal), c = g.component < 0 ? 0 : static_cast<std::size_t>(g.component);
    std::vector<double> y(t_.size());
    for (std::size_t s = 0; s < y.size(); ++s) y[s] = a.data[(static_cast<std::size_t>(row) * t_.size() + s) * k + c];
    return y;
  }

 private:
  bool has(const std::string& n) const { return std::find(names_.begin(), names_.end(), n) != names_.end(); }
  std::size_t width(const std::string& n) const {
    const auto d = f_.dims(group_ + "/" + n);
    return d.size() == (rows_ ? 3u : 2u) ? d.back() : 1;
  }
  const storage::Array<double>& array(const std::string& n) const {
    auto it = cache_.find(n);
    if (it == cache_.end()) it = cache_.emplace(n, f_.read_array_double(group_ + "/" + n)).first;
    return it->second;
  }

  const storage::H5File& f_;
  std::string group_;
  bool rows_;
  std::vector<std::string> names_;
  std::vector<double> t_;
  mutable std::map<std::string, storage::Array<double>> cache_;
};

std::string value_text(const SignalGate& g, const GateValue& v) {
  std::ostringstream os;
  os.precision(6);
  if (g.func == "envelope")
    os << "worst margin " << (g.abs ? "|y|" : "y") << " - bound = " << v.value;
  else
    os << "value " << v.value;
  if (std::isfinite(v.t)) os << " at t = " << v.t << " s";
  if (!v.note.empty()) os << " (" << v.note << ")";
  if (g.func != "envelope") os << ' ' << g.op << ' ' << g.bound;
  return os.str();
}

/// A gate on the one trial of a trace file.
std::string check_trace(const storage::H5File& f, const SignalGate& g) {
  if (!g.controller.empty())
    throw InputError(InputProblem{{"--signal", 0, 0}, g.signal_text(), g.text, "a trace has one controller; write the signal without @" + g.controller});
  const StoredSeries series(f, "/timeseries", false);
  series.validate(g);
  const std::int64_t outcome = f.get_attr_int64("/metrics", "outcome");
  GateValue v = evaluate_gate(g, series.t(), series.samples(g, 0));
  std::string tail;
  if (outcome != 0) {
    std::ostringstream os;
    os << " (the trial failed: " << f.get_attr_string("/metrics", "outcome_name") << " at t = " << f.get_attr_double("/metrics", "failure_time") << " s)";
    tail = os.str();
    v.holds = false;
  }
  return std::string(v.holds ? "PASS " : "FAIL ") + g.text + ": " + value_text(g, v) + tail;
}

/// A gate on every stored successful trial of a campaign file.
std::string check_campaign(storage::H5File& f, const SignalGate& g) {
  auto problem = [&](const std::string& what) { return InputError(InputProblem{{"--signal", 0, 0}, g.signal_text(), g.text, what}); };
  std::string group;
  if (f.has_attr("/", "controllers")) {
    const auto names = f.get_attr_strings("/", "controllers");
    if (g.controller.empty())
      throw problem("this file has several controllers (" + join(names) + "); name one, e.g. " + g.signal + "@" + names.front());
    if (std::find(names.begin(), names.end(), g.controller) == names.end())
      throw problem("unknown controller '" + g.controller + "'; expected one of " + join(names));
    group = "/controllers/" + g.controller;
  } else if (!g.controller.empty()) {
    throw problem("this file has one controller (its campaign names no controllers); write the signal without @" + g.controller);
  }
  if (!f.has(group + "/timeseries/t"))
    throw problem("stored time series, and this file has none (the campaign's timeseries: stores every_nth and worst_k "
                  "trials, docs/CAMPAIGN.md); or check the trace of one trial (uamc replay ... -o trace.h5)");
  const StoredSeries series(f, group + "/timeseries", true);
  series.validate(g);
  const auto rows = f.read_array_int64(group + "/timeseries/trial_index").data;
  const auto table = storage::TrialTable::open(f, group.empty() ? "/trials" : group + "/trials");
  const auto status = table.status();
  const auto outcome = table.read_outcome();
  std::set<std::int64_t> seen;
  std::int64_t n_ok = 0, n_failed = 0, worst_trial = -1;
  bool all = true;
  GateValue worst;
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const std::int64_t trial = rows[r];
    if (trial < 0 || !seen.insert(trial).second) continue;
    const auto i = static_cast<std::size_t>(trial);
    if (!status[i] || outcome[i] != 0) {
      ++n_failed;
      continue;
    }
    const GateValue v = evaluate_gate(g, series.t(), series.samples(g, static_cast<std::int64_t>(r)));
    all &= v.holds;
    // The worst trial: a FAIL before a PASS, an undefined value first, then the larger value
    // for < <=, the smaller for > >=.
    auto rank = [&](const GateValue& x) {
      return std::make_tuple(!x.holds, std::isnan(x.value), std::isnan(x.value) ? 0.0 : (g.upper() ? x.value : -x.value));
    };
    if (worst_trial < 0 || rank(v) > rank(worst)) {
      worst = v;
      worst_trial = trial;
    }
    ++n_ok;
  }
  std::ostringstream os;
  if (n_ok == 0) {
    os << "FAIL " << g.text << ": no stored trial succeeded (" << n_failed << " failed)";
    return os.str();
  }
  os << (all ? "PASS " : "FAIL ") << g.text << ": " << value_text(g, worst) << " (the worst of " << n_ok
     << " stored successful trials: trial " << worst_trial;
  if (n_failed) os << "; " << n_failed << " failed trials left out";
  os << ')';
  return os.str();
}

}  // namespace

void check_signals(storage::H5File& f, const std::string& format, const std::vector<std::string>& gates, CheckReport& rep,
                   std::vector<InputProblem>& problems) {
  for (const auto& text : gates) {
    try {
      const SignalGate g = parse_signal_gate(text, "--signal");
      const std::string line = format == "uamc-trace" ? check_trace(f, g) : check_campaign(f, g);
      rep.all_passed &= line.rfind("PASS", 0) == 0;
      rep.lines.push_back(line);
    } catch (const InputError& e) {
      problems.insert(problems.end(), e.problems().begin(), e.problems().end());
    }
  }
}

}  // namespace uamc
