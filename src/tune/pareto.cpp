// The Pareto front of `pareto:` (docs/TUNE.md, "Pareto front"): a sweep over NLopt runs.
// Run k is the tuning's search (the same algorithm, start, constraints and failure penalty)
// with the objective
//
//     weighted:            error + weights[k] · effort + failure_penalty · failure_rate
//     epsilon-constraint:  error + failure_penalty · failure_rate,  effort <= epsilons[k]
//
// on the same evaluation trials as the main search (common random numbers), stored in its
// own evaluation table /pareto/run_K (the layout of /evaluations) and resumed like it. The
// front is the non-dominated set of (error, effort) over every evaluation that meets the
// tuning's constraints and whose trials all succeeded (so both statistics are over the same trials): those of every run,
// and those of the main search (run -1) when it records both statistics (p95 rms_pos_err and
// mean effort_torque it always records); written to /pareto/front. A weighted sum reaches only the convex part of a front by its optima; the
// filter over every evaluated candidate also keeps the non-convex points the runs passed.
#include <algorithm>
#include <cmath>
#include <limits>
#include <cstdio>
#include <numeric>

#include "storage/append_table.h"
#include "tune/tuner_parts.h"

namespace uamc::tune {

std::vector<std::size_t> non_dominated(const std::vector<std::pair<double, double>>& p) {
  std::vector<std::size_t> order(p.size());
  std::iota(order.begin(), order.end(), 0);
  // By effort, then error, then index: a point is dominated iff an earlier point in this
  // order has an error <= its error (strictly better in one, or equal in both: a duplicate).
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    if (p[a].second != p[b].second) return p[a].second < p[b].second;
    return p[a].first < p[b].first;
  });
  std::vector<std::size_t> out;
  for (std::size_t i : order) {
    if (!out.empty() && p[out.back()].first <= p[i].first) continue;
    out.push_back(i);
  }
  return out;
}

namespace detail {

namespace {

/// The run parameter (weight or epsilon) of run k.
double run_value(const ParetoSpec& p, std::size_t k) { return p.epsilon() ? p.epsilons[k] : p.weights[k]; }

/// The tuning with run k's objective (and, epsilon-constraint, its effort bound appended
/// after the tuning's constraints) and budget.
TuneSpec sweep_spec(const TuneSpec& spec, std::size_t k) {
  TuneSpec s = spec;
  const ParetoSpec& p = spec.pareto;
  if (p.epsilon()) {
    s.objective.terms = {{p.error, 1.0}};
    s.constraints.push_back({p.effort, true, p.epsilons[k]});
  } else {
    s.objective.terms = {{p.error, 1.0}, {p.effort, p.weights[k]}};
  }
  s.algorithm.max_evaluations = spec.pareto.max_evaluations;
  s.algorithm.multistart = std::min(spec.algorithm.multistart, spec.pareto.max_evaluations);
  return s;
}

std::string run_group(std::size_t k) { return "/pareto/run_" + std::to_string(k); }

void write_front(storage::H5File& f, const TuneSpec& spec, const ParetoResult& r) {
  const std::string g = "/pareto/front";
  if (f.has(g)) f.remove(g);
  f.create_group(g);
  f.set_attr(g, "n_points", static_cast<std::int64_t>(r.front.size()));
  f.set_attr(g, "candidates", r.candidates);
  std::vector<std::int64_t> run, ev;
  std::vector<double> w, err, eff;
  for (const auto& p : r.front) {
    run.push_back(p.run);
    ev.push_back(p.evaluation);
    w.push_back(p.weight);
    err.push_back(p.error);
    eff.push_back(p.effort);
  }
  const auto cols = eval_columns(sweep_spec(spec, 0));
  const char* par = spec.pareto.epsilon() ? "epsilon" : "weight";
  auto unit_of = [&](const std::string& col) {
    for (const auto& c : cols)
      if (c.name == col) return c.meta.unit;
    return std::string("1");
  };
  f.write_array<std::int64_t>(g + "/run", run, {"1", "sweep run of the point (/pareto/run_K; -1: the main search, /evaluations)", "", ""});
  f.write_array<std::int64_t>(g + "/evaluation", ev, {"1", "evaluation index within its run", "", ""});
  if (spec.pareto.epsilon())
    f.write_array<double>(g + "/" + par, w,
                          {unit_of("stats/" + spec.pareto.effort.name()), "effort bound of the point's run (NaN for the main search)", "", ""});
  else
    f.write_array<double>(g + "/" + par, w, {"1", "effort weight of the point's run (objective units per effort unit; NaN for the main search)", "", ""});
  f.write_array<double>(g + "/error", err,
                        {unit_of("stats/" + spec.pareto.error.name()), spec.pareto.error.name() + " on the evaluation trials", "", ""});
  f.write_array<double>(g + "/effort", eff,
                        {unit_of("stats/" + spec.pareto.effort.name()), spec.pareto.effort.name() + " on the evaluation trials", "", ""});
  for (std::size_t j = 0; j < spec.free.size(); ++j) {
    std::vector<double> gj;
    for (const auto& p : r.front) gj.push_back(p.gains[j]);
    f.write_array<double>(g + "/gains/" + spec.free[j].name, gj, {unit_of("gains/" + spec.free[j].name), "gain " + spec.free[j].name, "", ""});
  }
}

}  // namespace

bool run_pareto(storage::H5File& f, const TuneSpec& spec, const TuneOptions& opt, TuneSummary& sum) {
  const ParetoSpec& ps = spec.pareto;
  ParetoResult res;
  for (std::size_t k = 0; k < ps.runs(); ++k) res.weights.push_back(run_value(ps, k));
  f.create_group("/pareto");
  f.set_attr("/pareto", "method",
             std::string(ps.epsilon() ? "epsilon-constraint sweep: error + failure_penalty x failure_rate subject to effort <= epsilon, one NLopt run per epsilon"
                                      : "weighted sweep: error + weight x effort + failure_penalty x failure_rate, one NLopt run per weight"));
  f.set_attr("/pareto", "error", ps.error.name());
  f.set_attr("/pareto", "effort", ps.effort.name());
  f.set_attr("/pareto", ps.epsilon() ? "epsilons" : "weights", res.weights);
  f.set_attr("/pareto", "max_evaluations", ps.max_evaluations);
  const char* par = ps.epsilon() ? "epsilon" : "weight";
  for (std::size_t k = 0; k < ps.runs(); ++k) {
    const TuneSpec ss = sweep_spec(spec, k);
    const std::string g = run_group(k);
    const bool fresh = !f.has(g);
    storage::AppendTable t = fresh ? storage::AppendTable::create(f, g, eval_columns(ss)) : storage::AppendTable::open(f, g, eval_columns(ss));
    if (fresh) f.set_attr(g, par, res.weights[k]);
    std::vector<Evaluation> stored = read_evals(ss, t);
    if (opt.progress) {
      if (ps.epsilon())
        std::fprintf(stderr, "tune: pareto run %zu/%zu: %s subject to %s <= %g\n", k + 1, ps.runs(), ps.error.name().c_str(),
                     ps.effort.name().c_str(), res.weights[k]);
      else
        std::fprintf(stderr, "tune: pareto run %zu/%zu: %s + %g x %s\n", k + 1, ps.runs(), ps.error.name().c_str(), res.weights[k],
                     ps.effort.name().c_str());
    }
    TuneSummary rs;
    run_search(ss, opt, t, std::move(stored), rs);
    res.ran += rs.ran;
    res.reused += rs.reused;
    if (rs.interrupted) {
      sum.stop_reason = rs.stop_reason;
      return false;
    }
    f.set_attr(g, "n_evaluations", static_cast<std::int64_t>(rs.evaluations.size()));
    f.set_attr(g, "stop_reason", rs.stop_reason);
    res.runs.push_back(std::move(rs.evaluations));
  }
  // The candidates: every evaluation of the main search (run -1) whose statistics include
  // the error and the effort, then every evaluation of each run.
  std::vector<std::pair<double, double>> pts;
  std::vector<const Evaluation*> which;
  std::vector<std::int64_t> run_of;
  // Feasible for the front: the tuning's own constraints (the first ones of every run; an
  // epsilon run's effort bound, appended last, is not a requirement of the front).
  const std::size_t n_c = spec.constraints.size();
  auto add = [&](const TuneSpec& ss, const Evaluation& e, std::int64_t run) {
    double violation = 0;
    for (std::size_t i = 0; i < n_c; ++i) violation = std::max(violation, e.value.constraints[i]);
    if (violation > spec.algorithm.constraint_tol || e.value.n_failed > 0) return;
    const double err = recorded(ss, e.value, ps.error.name()), eff = recorded(ss, e.value, ps.effort.name());
    if (std::isnan(err) || std::isnan(eff)) return;  // the main search did not record them
    pts.emplace_back(err, eff);
    which.push_back(&e);
    run_of.push_back(run);
  };
  for (const Evaluation& e : sum.evaluations) add(spec, e, -1);
  for (std::size_t k = 0; k < res.runs.size(); ++k) {
    const TuneSpec ss = sweep_spec(spec, k);
    for (const Evaluation& e : res.runs[k]) add(ss, e, static_cast<std::int64_t>(k));
  }
  res.candidates = static_cast<std::int64_t>(pts.size());
  for (std::size_t i : non_dominated(pts)) {
    const Evaluation& e = *which[i];
    const double w = run_of[i] < 0 ? std::numeric_limits<double>::quiet_NaN() : res.weights[static_cast<std::size_t>(run_of[i])];
    res.front.push_back({run_of[i], e.index, w, e.x, e.gains, pts[i].first, pts[i].second});
  }
  write_front(f, spec, res);
  f.flush();
  sum.pareto = std::move(res);
  return true;
}

}  // namespace detail

}  // namespace uamc::tune
