#include "cli/options.h"

#include <cmath>
#include <sstream>
#include <string>

#include "common/error.h"
#include "config/number.h"

namespace uamc::cli {

namespace {

std::string shown(const std::string& text) { return text.size() > 40 ? text.substr(0, 37) + "..." : text; }

std::string number_text(double x) {  // the shortest text that reads back as x
  for (int digits = 1;; ++digits) {
    std::ostringstream s;
    s.precision(digits);
    s << x;
    if (digits >= 17 || std::stod(s.str()) == x) return s.str();
  }
}

InputError refuse(const std::string& option, const std::string& text, const std::string& expected) {
  return InputError(InputProblem{{option, 0, 0}, "", shown(text), expected});
}

}  // namespace

std::int64_t option_integer(const std::string& option, const std::string& text, std::int64_t lo, std::int64_t hi) {
  std::string why;
  if (auto v = config::parse_integer(text, lo, hi, &why)) return *v;
  throw refuse(option, text, why);
}

std::uint64_t option_seed(const std::string& option, const std::string& text) {
  std::string why;
  if (auto v = config::parse_unsigned(text, &why)) return *v;
  throw refuse(option, text, why);
}

double option_number(const std::string& option, const std::string& text, double lo, double hi, const std::string& unit) {
  const auto x = config::parse_finite(text);
  const std::string u = unit.empty() ? "" : " " + unit;
  const std::string range = "expected a finite number" +
                            (std::isinf(lo) && std::isinf(hi) ? std::string()
                             : std::isinf(hi)                 ? " >= " + number_text(lo)
                             : std::isinf(lo)                 ? " <= " + number_text(hi)
                                                              : " in [" + number_text(lo) + ", " + number_text(hi) + "]") +
                            u;
  if (!x || *x < lo || *x > hi) throw refuse(option, text, range);
  return *x;
}

double option_choice(const std::string& option, const std::string& text, const std::vector<double>& allowed) {
  const auto x = config::parse_finite(text);
  for (double a : allowed)
    if (x && *x == a) return a;
  std::string list;
  for (double a : allowed) list += (list.empty() ? "" : ", ") + number_text(a);
  throw refuse(option, text, "expected one of " + list);
}

int option_threads(const std::string& text, const std::string& option) {
  if (text.empty()) return 0;
  return static_cast<int>(option_integer(option, text, 0, kMaxThreads));
}

Shard option_shard(const std::string& s) {
  const auto slash = s.find('/');
  const auto fail = [&]() { return refuse("--shard", s, "expected I/N with integers 0 <= I < N, e.g. 0/4"); };
  if (slash == std::string::npos) throw fail();
  const auto i = config::parse_integer(s.substr(0, slash), 0, kMaxTrials - 1);
  const auto n = config::parse_integer(s.substr(slash + 1), 1, kMaxTrials);
  if (!i || !n || *i >= *n) throw fail();
  return {*i, *n};
}

std::string shell_quote(const std::string& text) {
  if (!text.empty() && text.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-./=:+,@%") ==
                           std::string::npos)
    return text;
  std::string out = "'";
  for (char ch : text) out += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return out + "'";
}

}  // namespace uamc::cli
