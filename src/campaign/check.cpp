#include "campaign/check.h"

#include <cmath>
#include <regex>
#include <sstream>

#include "campaign/statistics.h"
#include "common/error.h"
#include "sim/metrics.h"
#include "sim/outcome.h"
#include "storage/trial_table.h"

namespace uamc {

CheckReport check_requirements(const std::string& path, const std::vector<std::string>& reqs) {
  storage::H5File f = storage::H5File::open_ro(path);
  const std::string fmt = f.has_attr("/", "format") ? f.get_attr_string("/", "format") : "";
  if (fmt != "uamc-campaign")
    throw InputError(InputProblem{{path, 0, 0}, "format", fmt, "expected a uamc-campaign result file (written by uamc run)"});
  storage::TrialTable table = storage::TrialTable::open(f, "/trials");
  const auto status = table.status();
  const auto outcome = table.read_outcome();
  const std::int64_t n_done = table.n_done();
  if (n_done != table.n_rows())
    throw InputError(InputProblem{{path, 0, 0}, "", "", "the campaign is not complete (" + std::to_string(n_done) + " of " +
                                                           std::to_string(table.n_rows()) + " trials); resume or merge it first"});
  std::int64_t failures = 0;
  for (std::size_t i = 0; i < status.size(); ++i) failures += status[i] && outcome[i] != 0;

  static const std::regex re(R"(^\s*([A-Za-z_][A-Za-z0-9_.]*)\s*(\(\s*([A-Za-z_][A-Za-z0-9_]*)\s*\))?\s*(<=|>=|==|!=|<|>)\s*([-+0-9.eE]+)\s*$)");
  CheckReport rep;
  std::vector<InputProblem> problems;
  for (const auto& r : reqs) {
    std::smatch m;
    if (!std::regex_match(r, m, re)) {
      problems.push_back({{"--require", 0, 0}, "", r, "expected STAT(METRIC) OP NUMBER, e.g. 'p95(rms_pos_err) < 0.05', or failure_rate/failures/trials OP NUMBER"});
      continue;
    }
    const std::string head = m[1], metric = m[3], op = m[4];
    double bound = 0;
    try {
      bound = std::stod(m[5]);
    } catch (const std::exception&) {
      problems.push_back({{"--require", 0, 0}, "", r, "expected a number after " + op});
      continue;
    }
    double value = 0;
    if (!m[2].matched) {
      if (head == "failure_rate") value = n_done ? static_cast<double>(failures) / static_cast<double>(n_done) : 0.0;
      else if (head == "failures") value = static_cast<double>(failures);
      else if (head == "trials") value = static_cast<double>(n_done);
      else {
        problems.push_back({{"--require", 0, 0}, head, r, "expected failure_rate, failures, trials or STAT(METRIC)"});
        continue;
      }
    } else {
      if (!is_statistic_name(head)) {
        problems.push_back({{"--require", 0, 0}, head, r, "unknown statistic; expected mean, median, std, min, max, pNN or cvarNN"});
        continue;
      }
      if (metric_index(metric) < 0) {
        std::vector<std::string> names;
        for (const auto& d : kMetricDefs) names.push_back(d.name);
        const std::string s = closest_match(metric, names);
        problems.push_back({{"--require", 0, 0}, metric, r, "unknown metric" + (s.empty() ? std::string() : "; did you mean '" + s + "'?")});
        continue;
      }
      const auto col = table.read_metric(metric);
      std::vector<double> ok;
      for (std::size_t i = 0; i < col.size(); ++i)
        if (status[i] && outcome[i] == 0) ok.push_back(col[i]);
      value = *statistic(head, ok);
    }
    const bool pass = op == "<" ? value < bound : op == "<=" ? value <= bound : op == ">" ? value > bound
                    : op == ">=" ? value >= bound : op == "==" ? value == bound : value != bound;
    std::ostringstream os;
    os.precision(6);
    os << (pass ? "PASS " : "FAIL ") << (m[2].matched ? head + "(" + metric + ")" : head) << " = " << value << ' ' << op << ' ' << bound;
    rep.lines.push_back(os.str());
    rep.all_passed &= pass;
  }
  if (!problems.empty()) throw InputError(problems);
  return rep;
}

}  // namespace uamc
