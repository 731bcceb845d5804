// Errors a user can act on.
//
// InputError: bad user input (scenario, campaign or tuning files, command-line values). It
// carries file, line, column, the key, the offending value and what was expected, and is
// reported as `file:line:col: error: key 'k': value 'v': expected ...`. The CLI maps it to
// exit code 2 and writes no output file.
//
// Numerical faults during a trial are *not* exceptions: they are recorded outcomes
// (see sim/outcome.h).
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

namespace uamc {

struct SourceLocation {
  std::string file;  // path as given by the user
  int line = 0;      // 1-based; 0 = unknown
  int column = 0;    // 1-based; 0 = unknown
  SourceLocation() = default;
  SourceLocation(std::string f, int l = 0, int c = 0) : file(std::move(f)), line(l), column(c) {}  // NOLINT
  SourceLocation(const char* f, int l = 0, int c = 0) : file(f), line(l), column(c) {}            // NOLINT
};

// Constructors (not an aggregate): g++ 12 reports false -Wmaybe-uninitialized warnings for
// brace-initialised aggregates of strings in throw expressions.
struct InputProblem {
  SourceLocation where;
  std::string key;       // dotted path, e.g. "vehicle.mass"
  std::string value;     // the offending value as written ("" if missing)
  std::string expected;  // what would have been accepted
  InputProblem() = default;
  InputProblem(SourceLocation w, std::string k, std::string v, std::string e)
      : where(std::move(w)), key(std::move(k)), value(std::move(v)), expected(std::move(e)) {}
  std::string format() const;
};

class InputError : public std::runtime_error {
 public:
  explicit InputError(std::vector<InputProblem> problems);
  explicit InputError(InputProblem problem) : InputError(std::vector<InputProblem>{std::move(problem)}) {}
  const std::vector<InputProblem>& problems() const { return problems_; }

 private:
  std::vector<InputProblem> problems_;
};

/// The names separated by `sep` (for "expected one of a, b, c" in messages).
std::string join(const std::vector<std::string>& names, const std::string& sep = ", ");

/// Closest candidate by edit distance, or "" when none is close (for "did you mean ...?").
std::string closest_match(const std::string& word, const std::vector<std::string>& candidates);

}  // namespace uamc
