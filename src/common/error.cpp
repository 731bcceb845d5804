#include "common/error.h"

#include <algorithm>
#include <sstream>

namespace uamc {

std::string InputProblem::format() const {
  std::ostringstream os;
  os << (where.file.empty() ? "<input>" : where.file);
  if (where.line > 0) os << ':' << where.line;
  if (where.column > 0) os << ':' << where.column;
  os << ": error:";
  if (!key.empty()) os << " key '" << key << "':";
  if (!value.empty()) os << " value '" << value << "':";
  os << ' ' << expected;
  return os.str();
}

static std::string join(const std::vector<InputProblem>& ps) {
  std::string s;
  for (size_t i = 0; i < ps.size(); ++i) {
    if (i) s += '\n';
    s += ps[i].format();
  }
  return s;
}

InputError::InputError(std::vector<InputProblem> problems)
    : std::runtime_error(join(problems)), problems_(std::move(problems)) {}

static size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t sub = prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, sub});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::string join(const std::vector<std::string>& names, const std::string& sep) {
  std::string s;
  for (std::size_t i = 0; i < names.size(); ++i) s += (i ? sep : "") + names[i];
  return s;
}

std::string closest_match(const std::string& word, const std::vector<std::string>& candidates) {
  std::string best;
  size_t best_d = std::max<size_t>(2, word.size() / 3) + 1;
  for (const auto& c : candidates) {
    const size_t d = edit_distance(word, c);
    if (d < best_d) {
      best_d = d;
      best = c;
    }
  }
  return best;
}

}  // namespace uamc
