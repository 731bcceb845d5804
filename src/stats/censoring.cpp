#include "stats/censoring.h"

#include <cmath>

#include "storage/h5file.h"

namespace uamc {

const CensoredMetric* censoring_of(std::string_view metric) {
  for (const auto& c : kCensoredMetrics)
    if (metric == c.metric) return &c;
  return nullptr;
}

bool is_censored(double value, double bound) {
  return std::isfinite(value) && std::isfinite(bound) && value >= bound * (1 - 1e-9);
}

void mark_censored_metrics(storage::H5File& f, const std::string& trials_group) {
  for (const auto& c : kCensoredMetrics) {
    const std::string path = trials_group + "/metrics/" + c.metric;
    if (!f.has(path)) continue;
    f.set_attr(path, "censored_by", std::string(c.bound));
    f.set_attr(path, "censored_when",
               std::string("right-censored (a lower bound: the trial ") + c.missing + ") in every row where " + c.metric +
                   " >= (1 - 1e-9) * " + c.bound);
  }
}

std::string censoring_bound(const storage::H5File& f, const std::string& trials_group, const std::string& metric) {
  const std::string path = trials_group + "/metrics/" + metric;
  if (f.has(path) && f.has_attr(path, "censored_by")) return f.get_attr_string(path, "censored_by");
  const CensoredMetric* c = censoring_of(metric);
  return c ? c->bound : "";
}

std::vector<std::uint8_t> censored_rows(const std::vector<double>& values, const std::vector<double>& bounds) {
  std::vector<std::uint8_t> out(values.size(), 0);
  for (std::size_t i = 0; i < values.size() && i < bounds.size(); ++i) out[i] = is_censored(values[i], bounds[i]);
  return out;
}

}  // namespace uamc
