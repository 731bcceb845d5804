#include "campaign/check.h"

#include <cmath>
#include <map>
#include <memory>
#include <sstream>

#include "stats/censoring.h"
#include "stats/signal_check.h"
#include "stats/stat_expr.h"
#include "campaign/verify.h"
#include "common/error.h"
#include "sim/metrics.h"
#include "sim/outcome.h"
#include "storage/trial_table.h"

namespace uamc {

namespace {

/// The trial tables of a result file by controller name ("" for the one /trials table),
/// each as the sample its requirements are evaluated on.
class Tables {
 public:
  Tables(storage::H5File& f, const std::string& path) {
    if (f.has_attr("/", "controllers")) {
      names_ = f.get_attr_strings("/", "controllers");
      for (const auto& n : names_) add(f, path, n, "/controllers/" + n + "/trials");
    } else {
      add(f, path, "", "/trials");
    }
  }

  /// The sample of a term's controller, or an InputError naming the choices.
  const RequirementSample& sample(const StatTerm& t, const std::string& text) const {
    auto problem = [&](const std::string& what) { return InputError(InputProblem{{"--require", 0, 0}, t.text(), text, what}); };
    if (names_.empty() && !t.controller.empty())
      throw problem("this file has one controller (its campaign names no controllers); write the term without @" + t.controller);
    if (!names_.empty() && t.controller.empty()) {
      StatTerm e = t;
      e.controller = names_.front();
      throw problem("this file has several controllers (" + join(names_) + "); name one in every term, e.g. " + e.text());
    }
    const auto it = samples_.find(t.controller);
    if (it == samples_.end()) {
      const std::string s = closest_match(t.controller, names_);
      throw problem("unknown controller '" + t.controller + "'; " +
                    (s.empty() ? "expected one of " + join(names_) : "did you mean '" + s + "'?"));
    }
    return it->second;
  }

 private:
  void add(storage::H5File& f, const std::string& path, const std::string& name, const std::string& group) {
    auto table = std::make_shared<storage::TrialTable>(storage::TrialTable::open(f, group));
    const auto status = std::make_shared<std::vector<std::uint8_t>>(table->status());
    const auto outcome = std::make_shared<std::vector<std::int32_t>>(table->read_outcome());
    const std::int64_t n_done = table->n_done();
    if (n_done != table->n_rows())
      throw InputError(InputProblem{{path, 0, 0}, "", "", "the campaign is not complete (" + std::to_string(n_done) + " of " +
                                                             std::to_string(table->n_rows()) + " trials" +
                                                             (name.empty() ? "" : " of controller " + name) +
                                                             "); resume or merge it first"});
    RequirementSample s;
    s.done = n_done;
    for (std::size_t i = 0; i < status->size(); ++i) s.failures += (*status)[i] && (*outcome)[i] != 0;
    s.successful = [table, status, outcome](const std::string& metric) {
      const auto col = table->read_metric(metric);
      std::vector<double> ok;
      for (std::size_t i = 0; i < col.size(); ++i)
        if ((*status)[i] && (*outcome)[i] == 0) ok.push_back(col[i]);
      return ok;
    };
    const std::optional<Verification> v = read_verification(f, group);
    s.verify_error = [v, path](const std::string& metric) {
      if (!v)
        throw InputError(InputProblem{{path, 0, 0}, "verify_error(" + metric + ")", "",
                                      "a file with a verification: this one holds none (run the campaign with --verify K)"});
      return v->max_disagreement(metric);
    };
    // The censoring rule the file declares for each metric (censoring.h), read now.
    auto bounds = std::make_shared<std::map<std::string, std::string>>();
    for (const auto& m : table->metric_names()) {
      const std::string b = censoring_bound(f, group, m);
      if (!b.empty()) (*bounds)[m] = b;
    }
    s.censored = [table, status, outcome, bounds](const std::string& metric) {
      std::vector<std::uint8_t> flag;
      const auto it = bounds->find(metric);
      const auto col = table->read_metric(metric);
      const auto bound = it == bounds->end() ? std::vector<double>{} : table->read_metric(it->second);
      for (std::size_t i = 0; i < col.size(); ++i)
        if ((*status)[i] && (*outcome)[i] == 0) flag.push_back(!bound.empty() && is_censored(col[i], bound[i]));
      return flag;
    };
    samples_.emplace(name, std::move(s));
  }

  std::vector<std::string> names_;  // empty for a single-controller file
  std::map<std::string, RequirementSample> samples_;
};

}  // namespace

CheckReport check_requirements(const std::string& path, const std::vector<std::string>& reqs, const std::vector<std::string>& gates) {
  storage::H5File f = storage::H5File::open_ro(path);
  const std::string fmt = f.has_attr("/", "format") ? f.get_attr_string("/", "format") : "";
  if (fmt != "uamc-campaign" && !(fmt == "uamc-trace" && reqs.empty()))
    throw InputError(InputProblem{{path, 0, 0}, "format", fmt,
                                  fmt == "uamc-trace" ? "a uamc-campaign result file for --require (a trace of one trial takes --signal gates only)"
                                                      : "a uamc-campaign result file (uamc run) or, for --signal, a uamc-trace file (uamc sim, uamc replay)"});
  CheckReport rep;
  std::vector<InputProblem> problems;
  if (fmt == "uamc-trace") {
    check_signals(f, fmt, gates, rep, problems);
    if (!problems.empty()) throw InputError(problems);
    return rep;
  }
  const Tables tables(f, path);
  for (const auto& text : reqs) {
    Requirement r;
    TermValue value, rhs;
    try {
      r = parse_requirement(text, "--require");
      value = evaluate_term(r.term, tables.sample(r.term, text));
      if (r.rhs) {
        rhs = evaluate_term(*r.rhs, tables.sample(*r.rhs, text));
        r.bound = rhs.value;
      } else {
        rhs.value = rhs.upper = r.bound;
      }
    } catch (const InputError& e) {
      problems.insert(problems.end(), e.problems().begin(), e.problems().end());
      continue;
    }
    const bool pass = r.holds(value, rhs);
    std::ostringstream os;
    os.precision(6);
    os << (pass ? "PASS " : "FAIL ") << r.term.text() << " = " << value.value << ' ' << r.op << ' ';
    if (r.rhs) os << r.rhs->text() << " = ";
    os << r.bound;
    std::string notes = value.note();
    if (r.rhs && !rhs.note().empty()) notes += (notes.empty() ? "" : "; ") + r.rhs->text() + ": " + rhs.note();
    if (!notes.empty()) os << " (" << notes << ")";
    rep.lines.push_back(os.str());
    rep.all_passed &= pass;
  }
  check_signals(f, fmt, gates, rep, problems);
  if (!problems.empty()) throw InputError(problems);
  return rep;
}

}  // namespace uamc
