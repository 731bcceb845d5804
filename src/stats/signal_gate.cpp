#include "stats/signal_gate.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <sstream>

#include "stats/expr_cursor.h"
#include "common/error.h"
#include "config/number.h"

namespace uamc {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

bool is_func(const std::string& s) {
  return s == "max" || s == "min" || s == "maxabs" || s == "final" || s == "overshoot";
}

class GateParser : ExprCursor {
 public:
  GateParser(const std::string& text, const std::string& where) : ExprCursor(text, where) {}

  SignalGate parse() {
    SignalGate g;
    g.text = s_;
    const std::size_t at = mark();
    const std::string head = ident();
    if (is_func(head)) {
      g.func = head;
      expect('(');
      signal(g);
      if (peek(',')) {
        ++i_;
        g.has_window = true;
        g.t0 = time_value(nullptr, "the window start");
        expect(',');
        g.t1 = time_value(&g.t1_end, "the window end");
        if (!g.t1_end && !(g.t1 > g.t0)) fail("expected a window end greater than its start");
      }
      expect(')');
      g.op = op();
      const std::size_t num_at = mark();
      const auto b = number_token();
      if (!b) {
        i_ = num_at;
        fail("expected a finite number after " + g.op);
      }
      g.bound = *b;
    } else {
      if (head != "abs" && peek('(')) {
        i_ = at;
        fail("unknown function '" + head + "'; expected max min maxabs final overshoot, e.g. max(tilt, 5, end) < 0.3, "
             "or SIGNAL OP envelope(T: B, ...)");
      }
      g.func = "envelope";
      if (head == "abs" && peek('(')) {
        ++i_;
        g.abs = true;
        signal(g);
        expect(')');
      } else {
        i_ = at;
        signal(g);
      }
      g.op = op();
      const std::size_t env_at = mark();
      if (ident_or_empty() != "envelope") {
        i_ = env_at;
        fail("expected envelope(T: B, ...) after " + g.op + " (a gate is FUNC(SIGNAL[, T0, T1]) OP NUMBER with FUNC one of "
             "max min maxabs final overshoot, or SIGNAL OP envelope(...))");
      }
      expect('(');
      g.t1_end = false;
      for (;;) {
        bool is_end = false;
        const std::size_t t_at = mark();
        const double t = time_value(&is_end, "a breakpoint time");
        if (g.t1_end) {
          i_ = t_at;
          fail("expected no breakpoint after 'end'");
        }
        if (!g.envelope.empty() && !is_end && !(t > g.envelope.back().first)) {
          i_ = t_at;
          fail("expected breakpoint times strictly increasing");
        }
        g.t1_end = is_end;
        expect(':');
        const std::size_t b_at = mark();
        const auto b = number_token();
        if (!b) {
          i_ = b_at;
          fail("expected a finite bound after ':'");
        }
        g.envelope.emplace_back(t, *b);
        if (!peek(',')) break;
        ++i_;
      }
      expect(')');
      if (g.envelope.size() < 2) fail("expected at least two breakpoints T: B in the envelope");
    }
    skip();
    if (i_ != s_.size()) fail("unexpected text at the end of the gate");
    return g;
  }

 private:
  void signal(SignalGate& g) {
    mark();
    g.signal = ident();
    if (peek('[')) {
      ++i_;
      const std::size_t at = mark();
      std::size_t e = i_;
      while (e < s_.size() && std::isdigit(static_cast<unsigned char>(s_[e]))) ++e;
      std::string why;
      const auto k = config::parse_integer(s_.substr(i_, e - i_), 0, 63, &why);
      if (!k) {
        i_ = at;
        fail("expected a component index 0..63 (e.g. p[2])");
      }
      i_ = e;
      g.component = static_cast<int>(*k);
      expect(']');
    }
    if (peek('@')) {
      ++i_;
      const std::size_t start = i_;
      while (i_ < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[i_])) || s_[i_] == '_' || s_[i_] == '-')) ++i_;
      if (i_ == start) fail("expected a controller name after @");
      g.controller = s_.substr(start, i_ - start);
    }
  }

  std::string op() {
    skip();
    for (const char* o : {"<=", ">=", "<", ">"}) {
      const std::string t = o;
      if (s_.compare(i_, t.size(), t) == 0) {
        i_ += t.size();
        return t;
      }
    }
    fail("expected a comparison < <= > or >= (a bound on a signal is one-sided)");
  }

  /// A time in seconds, or `end` when `is_end` is given.
  double time_value(bool* is_end, const std::string& what) {
    const std::size_t at = mark();
    if (is_end && s_.compare(i_, 3, "end") == 0) {
      i_ += 3;
      *is_end = true;
      return std::numeric_limits<double>::infinity();
    }
    if (is_end) *is_end = false;
    const auto v = number_token();
    if (!v || *v < 0) {
      i_ = at;
      fail("expected " + what + " in seconds (a finite number >= 0" + std::string(is_end ? " or end)" : ")"));
    }
    return *v;
  }

  /// A number ending at a space or one of , : ) (nullopt when it is not a finite number).
  std::optional<double> number_token() {
    skip();
    const std::size_t start = i_;
    while (i_ < s_.size() && !std::isspace(static_cast<unsigned char>(s_[i_])) && s_[i_] != ',' && s_[i_] != ':' && s_[i_] != ')')
      ++i_;
    return config::parse_finite(s_.substr(start, i_ - start));
  }

  std::string ident_or_empty() {
    const std::size_t start = i_;
    while (i_ < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[i_])) || s_[i_] == '_')) ++i_;
    return s_.substr(start, i_ - start);
  }
  std::string ident() {
    const std::string s = ident_or_empty();
    if (s.empty()) fail("expected a signal name or max min maxabs final overshoot (e.g. max(tilt, 5, end) < 0.3)");
    return s;
  }
};

bool compare(double v, const std::string& op, double b) {
  if (std::isnan(v)) return false;
  return op == "<" ? v < b : op == "<=" ? v <= b : op == ">" ? v > b : v >= b;
}

}  // namespace

std::string SignalGate::signal_text() const {
  std::string s = signal;
  if (component >= 0) {
    s += '[';
    s += std::to_string(component);
    s += ']';
  }
  if (!controller.empty()) {
    s += '@';
    s += controller;
  }
  return s;
}

SignalGate parse_signal_gate(const std::string& text, const std::string& where) { return GateParser(text, where).parse(); }

std::string gate_geometry_json(const SignalGate& g) {
  auto str = [](const std::string& v) {
    std::string o = "\"";
    for (char c : v) {
      if (c == '"' || c == '\\') o += '\\';
      if (static_cast<unsigned char>(c) < 0x20) continue;
      o += c;
    }
    return o + "\"";
  };
  auto num = [](double v) {
    if (!std::isfinite(v)) return std::string("null");
    char b[32];
    std::snprintf(b, sizeof b, "%.17g", v);
    return std::string(b);
  };
  const bool env = g.func == "envelope";
  std::ostringstream o;
  o << "{\"text\": " << str(g.text) << ", \"func\": " << str(g.func) << ", \"signal\": " << str(g.signal)
    << ", \"component\": " << g.component << ", \"abs\": " << (g.abs ? "true" : "false") << ", \"controller\": " << str(g.controller)
    << ", \"op\": " << str(g.op);
  if (env) {
    o << ", \"envelope\": [";
    for (std::size_t i = 0; i < g.envelope.size(); ++i) {
      const bool end = i + 1 == g.envelope.size() && g.t1_end;
      o << (i ? ", " : "") << "[" << (end ? std::string("null") : num(g.envelope[i].first)) << ", " << num(g.envelope[i].second) << "]";
    }
    o << "]";
  } else {
    o << ", \"bound\": " << num(g.bound) << ", \"t0\": " << (g.has_window ? num(g.t0) : "null")
      << ", \"t1\": " << (g.has_window && !g.t1_end ? num(g.t1) : "null");
  }
  o << "}";
  return o.str();
}

GateValue evaluate_gate(const SignalGate& g, const std::vector<double>& t, const std::vector<double>& y) {
  const double t_last = t.empty() ? 0.0 : t.back();
  double lo = 0, hi = t_last;
  if (g.func == "envelope") {
    lo = g.envelope.front().first;
    hi = g.t1_end ? t_last : g.envelope.back().first;
  } else if (g.has_window) {
    lo = g.t0;
    hi = g.t1_end ? t_last : g.t1;
  } else if (!t.empty()) {
    lo = t.front();
  }
  std::vector<std::size_t> idx;
  for (std::size_t i = 0; i < t.size() && i < y.size(); ++i)
    if (t[i] >= lo && t[i] <= hi) idx.push_back(i);
  if (idx.empty()) {
    std::ostringstream os;
    os << "a window with stored samples; [" << lo << ", " << hi << "] s holds none (the series spans ["
       << (t.empty() ? 0.0 : t.front()) << ", " << t_last << "] s)";
    throw InputError(InputProblem{{"--signal", 0, 0}, "", g.text, os.str()});
  }
  GateValue r;
  for (const std::size_t i : idx)
    if (!std::isfinite(y[i])) {
      r.value = kNaN;
      r.t = t[i];
      r.note = "non-finite sample";
      return r;
    }
  auto better = [&](double a, double b) { return g.upper() ? a > b : a < b; };  // a is worse than b
  if (g.func == "final") {
    r.value = y[idx.back()];
    r.t = t[idx.back()];
  } else if (g.func == "overshoot") {
    const double y0 = y[idx.front()], yf = y[idx.back()];
    if (yf == y0) {
      r.value = kNaN;
      r.t = kNaN;
      r.note = "no step: the last sample equals the first";
      return r;
    }
    const double s = yf > y0 ? 1.0 : -1.0;
    double worst = 0;
    r.t = t[idx.front()];
    for (const std::size_t i : idx)
      if (s * (y[i] - yf) > worst) {
        worst = s * (y[i] - yf);
        r.t = t[i];
      }
    r.value = worst / std::abs(yf - y0);
  } else if (g.func == "envelope") {
    // b(t): linear between breakpoints; an `end` breakpoint sits at the last sample.
    std::vector<std::pair<double, double>> pts = g.envelope;
    if (g.t1_end) pts.back().first = std::max(t_last, pts[pts.size() - 2].first);
    auto bound_at = [&](double tt) {
      std::size_t k = 1;
      while (k + 1 < pts.size() && tt > pts[k].first) ++k;
      const auto& [ta, ba] = pts[k - 1];
      const auto& [tb, bb] = pts[k];
      return tb > ta ? ba + (bb - ba) * (tt - ta) / (tb - ta) : bb;
    };
    bool first = true;
    for (const std::size_t i : idx) {
      const double m = (g.abs ? std::abs(y[i]) : y[i]) - bound_at(t[i]);
      if (first || better(m, r.value)) {
        r.value = m;
        r.t = t[i];
        first = false;
      }
    }
    r.holds = compare(r.value, g.op, 0.0);
    return r;
  } else {
    bool first = true;
    for (const std::size_t i : idx) {
      const double v = g.func == "maxabs" ? std::abs(y[i]) : y[i];
      if (first || (g.func == "min" ? v < r.value : v > r.value)) {
        r.value = v;
        r.t = t[i];
        first = false;
      }
    }
  }
  r.holds = compare(r.value, g.op, g.bound);
  return r;
}

}  // namespace uamc
