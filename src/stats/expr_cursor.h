// The cursor the one-line expression parsers share (stat_expr.cpp: `check --require` and
// `--until`; signal_gate.cpp: `check --signal`): a position in the text, whitespace skipping,
// and a located refusal naming the column (InputError, exit 2).
#pragma once

#include <cctype>
#include <cstddef>
#include <string>

#include "common/error.h"

namespace uamc {

class ExprCursor {
 protected:
  ExprCursor(const std::string& text, const std::string& where) : s_(text), where_(where) {}

  void skip() {
    while (i_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[i_]))) ++i_;
  }
  /// Skips whitespace and returns the position (to point a later refusal at this token).
  std::size_t mark() {
    skip();
    return i_;
  }
  /// Whether the next non-blank character is c (not consumed).
  bool peek(char c) {
    skip();
    return i_ < s_.size() && s_[i_] == c;
  }
  void expect(char c) {
    if (!peek(c)) fail(std::string("expected '") + c + "'");
    ++i_;
  }
  [[noreturn]] void fail(const std::string& what) const {
    throw InputError(InputProblem{{where_, 1, static_cast<int>(i_) + 1}, "", s_, what});
  }

  const std::string& s_;
  std::string where_;
  std::size_t i_ = 0;
};

}  // namespace uamc
