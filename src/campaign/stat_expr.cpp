#include "campaign/stat_expr.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <sstream>

#include "campaign/intervals.h"
#include "campaign/statistics.h"
#include "campaign/expr_cursor.h"
#include "common/error.h"
#include "config/number.h"
#include "sim/metrics.h"

namespace uamc {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

bool is_count(const std::string& s) { return s == "failure_rate" || s == "failures" || s == "trials"; }

/// "halfwidth95" -> ("halfwidth", 0.95); false when `s` is no bound name.
bool split_bound(const std::string& s, std::string& kind, double& confidence) {
  for (const char* k : {"halfwidth", "upper", "lower"}) {
    const std::string p = k;
    if (s.rfind(p, 0) != 0 || s.size() == p.size()) continue;
    const std::string level = s.substr(p.size());
    // Digits with at most one decimal point (halfwidth95, upper99.9): no sign, no exponent.
    if (level.find_first_not_of("0123456789.") != std::string::npos || !std::isdigit(static_cast<unsigned char>(level[0])) ||
        std::count(level.begin(), level.end(), '.') > 1)
      return false;
    const double v = config::parse_finite(level).value_or(0.0);
    if (!(v > 0 && v < 100)) return false;
    kind = p;
    confidence = v / 100.0;
    return true;
  }
  return false;
}

class Parser : ExprCursor {
 public:
  Parser(const std::string& text, const std::string& where) : ExprCursor(text, where) {}

  Requirement parse() {
    Requirement r;
    r.text = s_;
    r.term = term();
    skip();
    static constexpr const char* ops[] = {"<=", ">=", "==", "!=", "<", ">"};
    for (const char* op : ops)
      if (s_.compare(i_, std::string(op).size(), op) == 0) {
        r.op = op;
        i_ += r.op.size();
        break;
      }
    if (r.op.empty()) fail("expected a comparison (< <= > >= == !=) after " + r.term.text());
    skip();
    if (i_ < s_.size() && (std::isalpha(static_cast<unsigned char>(s_[i_])) || s_[i_] == '_')) {
      r.rhs = term();
      skip();
      if (i_ != s_.size()) fail("unexpected text after " + r.rhs->text());
      return r;
    }
    const std::size_t start = i_;
    while (i_ < s_.size() && !std::isspace(static_cast<unsigned char>(s_[i_]))) ++i_;
    const std::string num = s_.substr(start, i_ - start);
    const auto bound = config::parse_finite(num);  // the one number syntax (config/number.h)
    r.bound = bound.value_or(0.0);
    if (!bound) {
      i_ = start;
      fail("expected a finite number after " + r.op);
    }
    skip();
    if (i_ != s_.size()) fail("unexpected text after the number");
    return r;
  }

 private:
  StatTerm term() {
    StatTerm t;
    const std::size_t at = mark();
    std::string head = ident();
    if (split_bound(head, t.bound, t.confidence)) {
      expect('(');
      const std::size_t inner_at = mark();
      head = ident();
      if (head == "failure_rate") {
        t.stat = head;
        t.controller = controller_suffix();
      } else if (head == "mean" || head == "median" || (head.size() > 1 && head[0] == 'p' && is_statistic_name(head))) {
        t.stat = head;
        t.metric = metric_arg(&t.controller);
      } else {
        i_ = inner_at;
        fail("a confidence bound takes failure_rate, mean(METRIC), median(METRIC) or pNN(METRIC)");
      }
      expect(')');
      return t;
    }
    if (is_count(head)) {
      t.stat = head;
      t.controller = controller_suffix();
      return t;
    }
    if (head == "verify_error") {  // campaign/verify.h
      t.stat = head;
      t.metric = metric_arg(&t.controller);
      return t;
    }
    if (!is_statistic_name(head)) {
      i_ = at;
      fail("expected failure_rate, failures, trials, STAT(METRIC) (STAT: mean median std min max pNN cvarNN), "
           "verify_error(METRIC) or halfwidthNN/upperNN/lowerNN(...)");
    }
    t.stat = head;
    t.metric = metric_arg(&t.controller);
    return t;
  }

  /// An optional "@NAME" (letters, digits, _ and -).
  std::string controller_suffix() {
    skip();
    if (i_ >= s_.size() || s_[i_] != '@') return "";
    ++i_;
    skip();
    const std::size_t start = i_;
    while (i_ < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[i_])) || s_[i_] == '_' || s_[i_] == '-')) ++i_;
    if (i_ == start) fail("expected a controller name after @");
    return s_.substr(start, i_ - start);
  }

  std::string metric_arg(std::string* controller = nullptr) {
    expect('(');
    const std::size_t at = mark();
    const std::string m = ident();
    if (metric_index(m) < 0) {
      std::vector<std::string> names;
      for (const auto& d : kMetricDefs) names.push_back(d.name);
      const std::string s = closest_match(m, names);
      i_ = at;
      fail("unknown metric '" + m + "'" + (s.empty() ? std::string() : "; did you mean '" + s + "'?"));
    }
    if (controller) *controller = controller_suffix();
    expect(')');
    return m;
  }

  std::string ident() {
    const std::size_t start = i_;
    while (i_ < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[i_])) || s_[i_] == '_' || s_[i_] == '.')) ++i_;
    if (i_ == start) fail("expected a name");
    return s_.substr(start, i_ - start);
  }
};

}  // namespace

std::string StatTerm::text() const {
  const std::string at = controller.empty() ? "" : "@" + controller;
  std::string inner = metric.empty() ? stat + at : stat + "(" + metric + at + ")";
  if (bound.empty()) return inner;
  std::ostringstream os;
  os << bound << confidence * 100 << "(" << inner << ")";
  return os.str();
}

bool Requirement::holds(double v) const {
  if (std::isnan(v)) return false;
  return op == "<" ? v < bound : op == "<=" ? v <= bound : op == ">" ? v > bound : op == ">=" ? v >= bound
       : op == "==" ? v == bound : v != bound;
}

Requirement parse_requirement(const std::string& text, const std::string& where) { return Parser(text, where).parse(); }

double evaluate(const StatTerm& t, const TrialSample& s) {
  if (t.bound.empty()) {
    if (t.stat == "failure_rate") return s.done ? static_cast<double>(s.failures) / static_cast<double>(s.done) : kNaN;
    if (t.stat == "failures") return static_cast<double>(s.failures);
    if (t.stat == "trials") return static_cast<double>(s.done);
    if (t.stat == "verify_error") return s.verify_error ? s.verify_error(t.metric) : kNaN;
    return statistic(t.stat, s.successful(t.metric)).value_or(kNaN);
  }
  const bool two_sided = t.bound == "halfwidth";
  ConfidenceInterval iv;
  if (t.stat == "failure_rate") {
    iv = clopper_pearson(s.failures, s.done, t.confidence, two_sided);
  } else if (t.stat == "mean") {
    iv = mean_interval(s.successful(t.metric), t.confidence, two_sided);
  } else {
    const double q = t.stat == "median" ? 50.0 : std::strtod(t.stat.c_str() + 1, nullptr);
    iv = quantile_interval(s.successful(t.metric), q / 100.0, t.confidence, two_sided);
  }
  return t.bound == "halfwidth" ? iv.halfwidth() : t.bound == "upper" ? iv.upper : iv.lower;
}

}  // namespace uamc
