#include "campaign/trace_file.h"

#include <optional>

#include "campaign/output_file.h"
#include "config/scenario_yaml.h"
#include "storage/series_writer.h"

namespace uamc {

namespace {

/// TraceSink over storage::SeriesWriter (a trace's /timeseries group).
class H5TraceSink final : public TraceSink {
 public:
  explicit H5TraceSink(storage::H5File& f) : f_(f) {}
  void begin(const std::vector<SignalSpec>& signals) override {
    std::vector<storage::SignalSpec> specs;
    for (const auto& s : signals)
      specs.push_back({s.name, static_cast<std::size_t>(s.width), {s.unit, s.description, s.frame, s.components}});
    // deflate level 1: about 3x cheaper than 4 for double data, ~10 % larger (README, Speed).
    w_.emplace(f_, "/timeseries", std::move(specs), 4096, 1);
  }
  void append(const double* row) override { w_->append(row); }
  void end() override { w_->finish(); }

 private:
  storage::H5File& f_;
  std::optional<storage::SeriesWriter> w_;
};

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
  {
    storage::H5File f = storage::H5File::create(out.temp_path(), true);
    write_file_header(f, "uamc-trace", command_line());
    f.write_string("/scenario", emit_scenario(sc), {"1", "resolved scenario (every parameter), YAML", "", ""});
    f.write_string("/scenario_source", scenario_source, {"1", "the scenario as given", "", ""});
    H5TraceSink sink(f);
    TrialRunner runner;
    res = runner.run(sc, &sink);
    write_metrics_group(f, "/metrics", res);
    f.close();
  }
  out.commit();
  return res;
}

}  // namespace uamc
