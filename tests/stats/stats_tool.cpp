// Helper of tests/analysis/test_stats_cpp.py: uamc's C++ statistics on numbers read from
// stdin, one request a line, one answer a line, values as C hex floats (%a: exact), so the
// test can compare analysis/stats.py with them bit for bit.
//   ranks N Q C TWO_SIDED   -> "L U", quantile_ranks (intervals.h)
//   stat NAME X1 X2 ...     -> statistic(NAME, x) (statistics.h), e.g. p95, cvar95, mean
//   interval Q C X1 X2 ...  -> the two-sided order-statistic interval "LO HI"
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "stats/intervals.h"
#include "stats/statistics.h"

namespace {

std::vector<double> values(std::istringstream& in) {
  std::vector<double> x;
  std::string w;
  while (in >> w) x.push_back(std::strtod(w.c_str(), nullptr));
  return x;
}

}  // namespace

int main() {
  std::string line;
  while (std::getline(std::cin, line)) {
    std::istringstream in(line);
    std::string cmd;
    in >> cmd;
    if (cmd == "ranks") {
      long long n = 0;
      double q = 0, c = 0;
      int two = 1;
      in >> n >> q >> c >> two;
      const uamc::QuantileRanks r = uamc::quantile_ranks(n, q, c, two != 0);
      std::printf("%lld %lld\n", static_cast<long long>(r.lower), static_cast<long long>(r.upper));
    } else if (cmd == "stat") {
      std::string name;
      in >> name;
      const auto v = uamc::statistic(name, values(in));
      if (!v) {
        std::fprintf(stderr, "stats_tool: unknown statistic %s\n", name.c_str());
        return 2;
      }
      std::printf("%a\n", *v);
    } else if (cmd == "interval") {
      std::string qs, cs;
      in >> qs >> cs;
      const uamc::ConfidenceInterval iv = uamc::quantile_interval(values(in), std::strtod(qs.c_str(), nullptr),
                                                                  std::strtod(cs.c_str(), nullptr));
      std::printf("%a %a\n", iv.lower, iv.upper);
    } else if (!cmd.empty()) {
      std::fprintf(stderr, "stats_tool: unknown request %s\n", cmd.c_str());
      return 2;
    }
    std::fflush(stdout);
  }
  return 0;
}
