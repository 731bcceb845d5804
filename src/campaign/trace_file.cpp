#include "campaign/trace_file.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "campaign/output_file.h"
#include "config/scenario_yaml.h"
#include "storage/series_writer.h"

namespace uamc {

namespace {

/// TraceSink over storage::SeriesWriter (a trace's /timeseries group).
class H5TraceSink final : public TraceSink {
 public:
  H5TraceSink(storage::H5File& f, std::size_t block_rows) : f_(f), block_rows_(block_rows) {}
  void begin(const std::vector<SignalSpec>& signals) override {
    std::vector<storage::SignalSpec> specs;
    for (const auto& s : signals)
      specs.push_back({s.name, static_cast<std::size_t>(s.width), {s.unit, s.description, s.frame, s.components}});
    // deflate level 1: about 3x cheaper than 4 for double data, ~10 % larger (docs/SPEED.md).
    w_.emplace(f_, "/timeseries", std::move(specs), block_rows_, 1);
  }
  void append(const double* row) override { w_->append(row); }
  void end() override { w_->finish(); }

 private:
  storage::H5File& f_;
  std::size_t block_rows_;
  std::optional<storage::SeriesWriter> w_;
};

// Rows per chunk: 4096, or fewer for a trace expected to be shorter. A chunk is compressed
// whole, zero padding included, so a 10-s trace (about 1000 rows at 100 Hz) in 4096-row
// chunks spent most of its compression on padding (docs/SPEED.md). Only a hint: the trace
// is exact whatever the chunking.
std::size_t trace_block_rows(const Scenario& sc) {
  const double period = std::max(sc.run.log_period, sc.physics.dt);
  const double rows = std::floor(sc.run.duration / period) + 1.0;
  return static_cast<std::size_t>(std::clamp(rows, 1.0, 4096.0));
}

}  // namespace

void write_metrics_group(storage::H5File& f, const std::string& group, const TrialResult& r) {
  f.create_group(group);
  for (int i = 0; i < kNumMetrics; ++i) f.set_attr(group, kMetricDefs[i].name, r.metrics[i]);
  f.set_attr(group, "outcome", static_cast<std::int32_t>(r.outcome.code));
  f.set_attr(group, "outcome_name", outcome_name(r.outcome.code));
  f.set_attr(group, "failure_reason", r.outcome.reason);
  f.set_attr(group, "failure_time", r.outcome.time);
}

TrialResult write_trace_file(const std::string& path, bool overwrite, const Scenario& sc,
                             const std::string& scenario_source) {
  AtomicOutput out(path, overwrite);
  TrialResult res;
  try {
    storage::H5File f = storage::H5File::create(out.temp_path(), true);
    write_file_header(f, "uamc-trace", command_line());
    f.write_string("/scenario", emit_scenario(sc), {"1", "resolved scenario (every parameter), YAML", "", ""});
    f.write_string("/scenario_source", scenario_source, {"1", "the scenario as given", "", ""});
    {
      H5TraceSink sink(f, trace_block_rows(sc));
      TrialRunner runner;
      res = runner.run(sc, &sink);
    }  // the series' datasets closed before the file, so that its close writes (and checks) everything
    write_metrics_group(f, "/metrics", res);
    f.close();
  } catch (const storage::StorageError& e) {
    out.rethrow(e);
  }
  out.commit();
  return res;
}

}  // namespace uamc
