#include <nlopt.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <numeric>

#include "campaign/runner.h"
#include "sampling/sampling.h"
#include "sim/outcome.h"
#include "tune/mpi_tune.h"
#include "tune/tuner_parts.h"

namespace uamc::tune::detail {

std::optional<TrialSet> run_set(const Campaign& c, const TuneSpec& spec, const std::vector<double>& gains, int threads,
                                const TrialExecutor& executor, const std::atomic<bool>* cancel, std::int64_t first,
                                std::int64_t count) {
  if (count < 0) count = c.n_trials - first;
  const auto n = static_cast<std::size_t>(count);
  TrialSet ts;
  ts.outcome.assign(n, static_cast<std::int32_t>(Outcome::kNotRun));
  ts.metrics.resize(n);
  std::vector<std::int64_t> idx(n);
  std::iota(idx.begin(), idx.end(), first);
  std::size_t got = 0;
  if (cancel && cancel->load()) return std::nullopt;
  if (n == 0) return ts;
  require_valid_gains(spec.free, gains, c.base, c.base_origins, spec.file);
  execute(  // over every MPI rank under mpirun (mpi_tune.h: the payload), else run_trials
      executor, c, idx, threads, {},
      [&](TrialRecord&& r) {
        const auto k = static_cast<std::size_t>(r.index - first);
        ts.outcome[k] = static_cast<std::int32_t>(r.result.outcome.code);
        ts.metrics[k] = r.result.metrics.values;
        ++got;
      },
      cancel, {[&](Scenario& s) { apply_gains(spec.free, gains, s); }, trial_job(spec, c, gains)});
  if (got != n) return std::nullopt;
  return ts;
}

bool better(const Evaluation& a, const Evaluation& b) {
  if (a.feasible != b.feasible) return a.feasible;
  if (!a.feasible && a.value.max_violation() != b.value.max_violation()) return a.value.max_violation() < b.value.max_violation();
  return a.value.objective < b.value.objective;
}

namespace {

std::string lower(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

nlopt_algorithm nlopt_id(Algorithm a) {
  switch (a) {
    case Algorithm::kBobyqa: return NLOPT_LN_BOBYQA;
    case Algorithm::kSbplx: return NLOPT_LN_SBPLX;
    case Algorithm::kNelderMead: return NLOPT_LN_NELDERMEAD;
    case Algorithm::kCobyla: return NLOPT_LN_COBYLA;
    case Algorithm::kIsres: return NLOPT_GN_ISRES;
    case Algorithm::kCrs2: return NLOPT_GN_CRS2_LM;
    case Algorithm::kMlsl: return NLOPT_G_MLSL_LDS;
    case Algorithm::kAuglag: return NLOPT_AUGLAG;
    case Algorithm::kGrid: break;  // no NLopt method (racing.cpp)
  }
  return NLOPT_LN_BOBYQA;
}

class Search;

struct ConstraintData {
  Search* search;
  std::size_t i;
};

class Search {
 public:
  Search(const TuneSpec& spec, const TuneOptions& opt, storage::AppendTable& table, std::vector<Evaluation> stored, TuneSummary& sum)
      : spec_(spec), opt_(opt), table_(table), stored_(std::move(stored)), sum_(sum),
        threads_(opt.threads > 0 ? opt.threads : omp_get_max_threads()), t0_(Clock::now()) {}

  void run();

 private:
  friend double objective_cb(unsigned, const double*, double*, void*);
  friend double constraint_cb(unsigned, const double*, double*, void*);

  /// The evaluation of x (memoised by its bits); nullptr when the search must stop.
  const Evaluation* evaluate(const std::vector<double>& x);
  double callback(const double* x, unsigned n, std::optional<std::size_t> constraint);
  void progress(const Evaluation& e);
  nlopt_opt make_opt(unsigned n) const;

  const TuneSpec& spec_;
  const TuneOptions& opt_;
  storage::AppendTable& table_;
  std::vector<Evaluation> stored_;
  TuneSummary& sum_;
  int threads_;
  Clock::time_point t0_;

  std::map<std::vector<std::uint64_t>, std::size_t> memo_;
  std::int64_t start_ = 0;
  std::int64_t start_budget_ = 0, start_count_ = 0;
  bool stop_all_ = false, stop_start_ = false;
  double time_used_ = 0;
  std::exception_ptr error_;
  nlopt_opt current_ = nullptr;
  bool announced_reuse_ = false;
};

double objective_cb(unsigned n, const double* x, double*, void* data) {
  return static_cast<Search*>(data)->callback(x, n, std::nullopt);
}

double constraint_cb(unsigned n, const double* x, double*, void* data) {
  auto* d = static_cast<ConstraintData*>(data);
  return d->search->callback(x, n, d->i);
}

double Search::callback(const double* x, unsigned n, std::optional<std::size_t> constraint) {
  auto fallback = [&] {
    if (current_) nlopt_force_stop(current_);
    if (sum_.evaluations.empty()) return 0.0;
    const Evaluation& last = sum_.evaluations.back();
    return constraint ? last.value.constraints[*constraint] : last.value.objective;
  };
  if (error_ || stop_all_ || stop_start_) return fallback();
  try {
    const Evaluation* e = evaluate(std::vector<double>(x, x + n));
    if (!e) return fallback();
    const double v = constraint ? e->value.constraints[*constraint] : e->value.objective;
    if (stop_all_ || stop_start_) nlopt_force_stop(current_);
    return v;
  } catch (...) {
    error_ = std::current_exception();
    stop_all_ = true;
    return fallback();
  }
}

const Evaluation* Search::evaluate(const std::vector<double>& x) {
  const auto key = bits_of(x);
  if (auto it = memo_.find(key); it != memo_.end()) return &sum_.evaluations[it->second];
  const auto k = static_cast<std::int64_t>(sum_.evaluations.size());
  if (k >= spec_.algorithm.max_evaluations || start_count_ >= start_budget_) {
    stop_start_ = true;
    return nullptr;
  }
  Evaluation e;
  if (k < static_cast<std::int64_t>(stored_.size())) {
    const Evaluation& s = stored_[k];
    if (bits_of(s.x) != key || s.start != start_)
      throw InputError(InputProblem{{opt_.output, 0, 0}, "", "",
                                    "cannot resume: evaluation " + std::to_string(k) +
                                        " of the file is at other gains than this run asks for (was the file written by another build?); "
                                        "start over with --overwrite"});
    e = s;
    e.reused = true;
    ++sum_.reused;
    if (!announced_reuse_ && opt_.progress) {
      std::fprintf(stderr, "tune: resuming: %zu evaluations stored in the file are taken from it\n", stored_.size());
      announced_reuse_ = true;
    }
  } else if (!std::all_of(x.begin(), x.end(), [](double v) { return std::isfinite(v); })) {
    // NLopt proposed a non-finite point (COBYLA with every tolerance 0 can, once its steps
    // underflow): not the tuning file's fault. Recorded as a failed evaluation (objective
    // +inf, infeasible), and the search stops.
    e.index = k;
    e.start = start_;
    e.x = x;
    e.gains.assign(spec_.free.size(), std::numeric_limits<double>::quiet_NaN());
    e.value.objective = std::numeric_limits<double>::infinity();
    e.value.constraints.assign(spec_.constraints.size(), std::numeric_limits<double>::infinity());
    e.value.stats.assign(spec_.recorded_stats().size(), std::numeric_limits<double>::quiet_NaN());
    e.feasible = false;
    append_eval(table_, e);
    ++sum_.ran;
  } else {
    if (spec_.algorithm.max_time_s > 0 && time_used_ >= spec_.algorithm.max_time_s) {
      stop_all_ = true;
      sum_.stop_reason = "max_time_s";
      return nullptr;
    }
    e.index = k;
    e.start = start_;
    e.x = x;
    e.gains = spec_.gains_of(x);
    const auto t0 = Clock::now();
    auto ts = run_set(spec_.campaign, spec_, e.gains, threads_, opt_.executor, opt_.cancel);
    if (!ts) {
      sum_.interrupted = true;
      stop_all_ = true;
      sum_.stop_reason = "interrupted";
      return nullptr;
    }
    e.value = evaluate_trials(spec_, *ts);
    e.wall_time = seconds_since(t0);
    e.feasible = e.value.max_violation() <= spec_.algorithm.constraint_tol;
    append_eval(table_, e);
    ++sum_.ran;
  }
  time_used_ += e.wall_time;
  ++start_count_;
  sum_.evaluations.push_back(std::move(e));
  memo_[key] = static_cast<std::size_t>(k);
  const Evaluation& cur = sum_.evaluations.back();
  if (sum_.best < 0 || better(cur, sum_.evaluations[sum_.best])) sum_.best = k;
  if (!cur.reused) progress(cur);
  if (opt_.on_evaluation) opt_.on_evaluation(k);
  if (!std::all_of(cur.x.begin(), cur.x.end(), [](double v) { return std::isfinite(v); })) {
    stop_all_ = true;
    sum_.stop_reason = "nonfinite_proposal";
    if (opt_.progress)
      std::fprintf(stderr, "tune: the optimiser proposed non-finite gains (NaN) at evaluation %lld: recorded as a failed evaluation; "
                           "the search stops (a tolerance > 0, e.g. xtol_rel, stops it earlier)\n", static_cast<long long>(k));
  } else if (k + 1 >= spec_.algorithm.max_evaluations) {
    stop_all_ = true;
    sum_.stop_reason = "max_evaluations";
  } else if (start_count_ >= start_budget_) {
    stop_start_ = true;
  }
  return &cur;
}

void Search::progress(const Evaluation& e) {
  if (!opt_.progress) return;
  const Evaluation& b = sum_.evaluations[sum_.best];
  std::fprintf(stderr, "tune: eval %lld/%lld  start %lld/%lld  objective %.6g%s  best %.6g (#%lld)  failed %lld/%lld  %.2f s/eval  elapsed %.0f s\n",
               static_cast<long long>(e.index + 1), static_cast<long long>(spec_.algorithm.max_evaluations),
               static_cast<long long>(e.start + 1), static_cast<long long>(spec_.algorithm.multistart), e.value.objective,
               e.feasible ? "" : " (infeasible)", b.value.objective, static_cast<long long>(b.index), static_cast<long long>(e.value.n_failed),
               static_cast<long long>(e.value.n_trials), e.wall_time, seconds_since(t0_));
  std::fflush(stderr);
}

nlopt_opt Search::make_opt(unsigned n) const {
  const AlgorithmSpec& a = spec_.algorithm;
  nlopt_opt o = nlopt_create(nlopt_id(a.name), n);
  if (!o) throw std::runtime_error("NLopt could not create the optimiser " + algorithm_name(a.name));
  auto common = [&](nlopt_opt p, bool local) {
    nlopt_set_lower_bounds1(p, 0.0);
    nlopt_set_upper_bounds1(p, 1.0);
    if (a.xtol_rel > 0) nlopt_set_xtol_rel(p, a.xtol_rel);
    if (a.xtol_abs > 0) nlopt_set_xtol_abs1(p, a.xtol_abs);
    if (a.ftol_rel > 0) nlopt_set_ftol_rel(p, a.ftol_rel);
    if (a.ftol_abs > 0) nlopt_set_ftol_abs(p, a.ftol_abs);
    if (local) nlopt_set_initial_step1(p, a.initial_step);
  };
  common(o, !is_global(a.name) && a.name != Algorithm::kAuglag);
  if (a.population > 0 && is_global(a.name)) nlopt_set_population(o, static_cast<unsigned>(a.population));
  if (a.name == Algorithm::kAuglag || a.name == Algorithm::kMlsl) {
    nlopt_opt l = nlopt_create(nlopt_id(a.local), n);
    common(l, true);
    nlopt_set_local_optimizer(o, l);
    nlopt_destroy(l);
  }
  // A guard against endless memoised re-queries; the real budget is counted in evaluate().
  nlopt_set_maxeval(o, static_cast<int>(std::min<std::int64_t>(100 * a.max_evaluations + 1000, 1 << 30)));
  return o;
}

void Search::run() {
  const AlgorithmSpec& a = spec_.algorithm;
  const auto n = static_cast<unsigned>(spec_.free.size());
  std::vector<ConstraintData> cdata;
  for (std::size_t i = 0; i < spec_.constraints.size(); ++i) cdata.push_back({this, i});
  for (start_ = 0; start_ < a.multistart && !stop_all_; ++start_) {
    const std::int64_t remaining = a.max_evaluations - static_cast<std::int64_t>(sum_.evaluations.size());
    if (remaining <= 0) break;
    start_budget_ = std::max<std::int64_t>(1, remaining / (a.multistart - start_));
    start_count_ = 0;
    stop_start_ = false;
    std::vector<double> x = spec_.x0();
    if (start_ > 0)
      for (unsigned j = 0; j < n; ++j)
        x[j] = uniform01(a.seed, static_cast<std::uint64_t>(start_), j, static_cast<std::uint32_t>(RandomStream::kFirstUser) + 7);
    // The start gains are always evaluation 0, before the optimiser runs.
    if (start_ == 0) {
      evaluate(x);
      if (error_) std::rethrow_exception(error_);
      if (stop_all_) break;
    }
    nlopt_opt o = make_opt(n);
    current_ = o;
    nlopt_set_min_objective(o, objective_cb, this);
    if (handles_constraints(a.name))
      for (auto& cd : cdata) nlopt_add_inequality_constraint(o, constraint_cb, &cd, a.constraint_tol);
    nlopt_srand(static_cast<unsigned long>(a.seed + static_cast<std::uint64_t>(start_)));
    double f = 0;
    const nlopt_result r = nlopt_optimize(o, x.data(), &f);
    current_ = nullptr;
    nlopt_destroy(o);
    if (error_) std::rethrow_exception(error_);
    std::string res = r == NLOPT_FORCED_STOP ? (stop_all_ ? sum_.stop_reason : std::string("start_budget")) : lower(nlopt_result_to_string(r));
    sum_.start_results.push_back(res);
    if (r < 0 && r != NLOPT_FORCED_STOP && r != NLOPT_ROUNDOFF_LIMITED)
      throw std::runtime_error("NLopt failed in start " + std::to_string(start_) + ": " + res);
  }
  if (sum_.stop_reason.empty()) sum_.stop_reason = sum_.start_results.empty() ? "max_evaluations" : sum_.start_results.back();
}

}  // namespace

void run_search(const TuneSpec& spec, const TuneOptions& opt, storage::AppendTable& table, std::vector<Evaluation> stored,
                TuneSummary& sum) {
  Search search(spec, opt, table, std::move(stored), sum);
  search.run();
}

}  // namespace uamc::tune::detail
