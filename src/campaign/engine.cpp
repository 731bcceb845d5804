#include "campaign/engine.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <string>

namespace uamc {

SeriesLayout series_layout(const Campaign& c, std::int64_t controller) {
  SeriesLayout L;
  const ControllerParams& cp = c.base_of(controller).controller;
  const auto sigs = trace_signals(cp);
  auto add = [&](const std::string& name) {
    for (const auto& s : L.signals)
      if (s.name == name) return;  // listed twice (or also through `telemetry`): stored once
    int off = 0;
    for (const auto& s : sigs) {
      if (s.name == name) {
        L.signals.push_back(s);
        L.offsets.push_back(off);
        L.row_width += s.width;
        return;
      }
      off += s.width;
    }
  };
  for (const auto& name : c.timeseries.signals) {
    if (name == kTelemetrySignals) {
      for (const auto& s : make_controller(cp)->telemetry_signals()) add(s.name);
    } else {
      add(name);
    }
  }
  const double dt = c.base.physics.dt;
  const long every = std::max(1L, std::lround(c.timeseries.period / dt));
  const long n_steps = std::lround(c.base.run.duration / dt);
  for (long k = 0; k * every <= n_steps; ++k) L.t.push_back(k * every * dt);
  return L;
}

namespace {

/// Keeps the selected columns of each logged row, in a preallocated S x width buffer.
class DownsampleSink final : public TraceSink {
 public:
  DownsampleSink(const SeriesLayout& L, std::vector<double>& out) : L_(L), out_(out) {}
  void begin(const std::vector<SignalSpec>& trace) override {
    // The layout was computed from the controller's kind; the trial's own trace must agree.
    for (std::size_t s = 0; s < L_.signals.size(); ++s) {
      int off = 0;
      std::size_t j = 0;
      while (j < trace.size() && trace[j].name != L_.signals[s].name) off += trace[j++].width;
      if (j == trace.size() || off != L_.offsets[s] || trace[j].width != L_.signals[s].width)
        throw std::logic_error("time-series layout: signal " + L_.signals[s].name + " is not where the layout has it");
    }
    out_.assign(L_.t.size() * L_.row_width, std::numeric_limits<double>::quiet_NaN());
    k_ = 0;
  }
  void append(const double* row) override {
    if (k_ >= L_.t.size()) return;
    double* o = out_.data() + k_ * L_.row_width;
    for (std::size_t s = 0; s < L_.offsets.size(); ++s)
      for (int j = 0; j < L_.signals[s].width; ++j) *o++ = row[L_.offsets[s] + j];
    ++k_;
  }
  void end() override {}

 private:
  const SeriesLayout& L_;
  std::vector<double>& out_;
  std::size_t k_ = 0;
};

}  // namespace

TrialWorker::TrialWorker(const Campaign& c) : c_(c), factory_(c) {
  for (std::int64_t k = 0; k < c.n_controllers(); ++k) L_.push_back(series_layout(c, k));
}

bool TrialWorker::run(std::int64_t index, bool series, const std::function<void(Scenario&)>& modify,
                      const std::atomic<bool>* cancel, TrialRecord& rec) {
  rec.index = index;
  rec.params.clear();
  rec.series.clear();
  Scenario sc = factory_.make(c_.job_trial(index), &rec.params, c_.job_controller(index));
  if (modify) modify(sc);
  if (series) {
    sc.run.log_period = c_.timeseries.period;
    DownsampleSink ds(L_[static_cast<std::size_t>(c_.job_controller(index))], rec.series);
    rec.result = runner_.run(sc, &ds, cancel);
  } else {
    rec.result = runner_.run(sc, nullptr, cancel);
  }
  return !rec.result.cancelled;
}

void run_trials(const Campaign& c, const std::vector<std::int64_t>& indices, int threads,
                const std::function<bool(std::int64_t)>& series_for, const RecordSink& sink,
                const std::atomic<bool>* cancel, const std::function<void(Scenario&)>& modify) {
  std::mutex mu;
  std::exception_ptr error;
  const long n = static_cast<long>(indices.size());
  if (threads <= 0) threads = omp_get_max_threads();
#pragma omp parallel num_threads(threads)
  {
    TrialWorker worker(c);
#pragma omp for schedule(dynamic, 1)
    for (long k = 0; k < n; ++k) {
      if ((cancel && cancel->load()) || error) continue;
      try {
        TrialRecord rec;
        const bool series = series_for && series_for(indices[k]);
        if (!worker.run(indices[k], series, modify, cancel, rec)) continue;
        std::lock_guard<std::mutex> lock(mu);
        sink(std::move(rec));
      } catch (...) {
        std::lock_guard<std::mutex> lock(mu);
        if (!error) error = std::current_exception();
      }
    }
  }
  if (error) std::rethrow_exception(error);
}

void execute(const TrialExecutor& exec, const Campaign& c, const std::vector<std::int64_t>& indices, int threads,
             const std::function<bool(std::int64_t)>& series_for, const RecordSink& sink, const std::atomic<bool>* cancel,
             const ScenarioChange& change) {
  if (exec) exec(c, indices, threads, series_for, sink, cancel, change);
  else run_trials(c, indices, threads, series_for, sink, cancel, change.apply);
}

}  // namespace uamc
