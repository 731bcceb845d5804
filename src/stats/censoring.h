// Right-censored metrics: a per-trial metric whose recorded value is, in some trials, only a
// lower bound of the quantity it names. settling_time is the one: a trial that has not
// settled when its run ends records the time it reached (sim/metrics.cpp), so its settling
// time is only known to be at least that.
//
// A result file marks it (docs/FORMAT.md): the dataset /trials/metrics/settling_time carries
// the string attribute censored_by = "sim_time" and censored_when (a sentence). A row's value
// v is censored when v >= b (1 - 1e-9), b that row's censored_by metric (the 1e-9 absorbs the
// rounding of the last step's t + dt against the run's end; settling happens at a step, so a
// settled trial is at least one physics step earlier). Files written before the attribute
// existed are read with the same rule (the table below), so they stay readable.
// analysis/report_metrics.py applies the same rule to the same attribute.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace uamc {

namespace storage {
class H5File;
}

struct CensoredMetric {
  const char* metric;   // the censored metric
  const char* bound;    // the metric holding its censoring bound in each row
  const char* missing;  // what a censored trial did not do, for messages ("did not settle")
};

inline constexpr std::array<CensoredMetric, 1> kCensoredMetrics = {{
    {"settling_time", "sim_time", "did not settle before the run ended"},
}};

/// The censoring of `metric`, or nullptr when it is always observed.
const CensoredMetric* censoring_of(std::string_view metric);

/// value >= bound (1 - 1e-9), both finite.
bool is_censored(double value, double bound);

/// Writes the censored_by / censored_when attributes on the censored metrics of a trial
/// table (group, e.g. "/trials").
void mark_censored_metrics(storage::H5File& f, const std::string& trials_group);

/// The bound metric of `metric` in a table as the file declares it (attribute censored_by),
/// else from kCensoredMetrics (files written before the attribute); "" when uncensored.
std::string censoring_bound(const storage::H5File& f, const std::string& trials_group, const std::string& metric);

/// Per row, whether `values` is censored by `bounds` (the two columns of one table).
std::vector<std::uint8_t> censored_rows(const std::vector<double>& values, const std::vector<double>& bounds);

}  // namespace uamc
