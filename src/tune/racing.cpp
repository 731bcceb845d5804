// algorithm.name: grid (docs/TUNE.md, "Grid and racing"). The candidates are the start
// (candidate 0) and the points of a regular grid of the normalised box, x_j = i_j / (P - 1)
// for i_j = 0 .. P - 1 (P = grid_points; the last gain varies fastest; a grid point equal to
// the start, bit for bit, is not repeated).
//
// Without `racing:` every candidate runs every evaluation trial. With it, successive halving
// (Jamieson and Talwalkar 2016, Li et al. 2018): rung r runs the alive candidates on the
// first n_r trials, n_0 = first_trials, n_{r+1} = min(N, eta n_r) (each candidate only runs
// the trials it has not run yet; the trials are a prefix of the campaign's sequence, the same
// for every candidate, so the comparison keeps common random numbers), ranks them as the best
// evaluation is ranked (feasible first, then violation, then objective on those n_r trials;
// ties: lower candidate number) and keeps the best ceil(alive / eta). When one is left it
// runs the remaining trials. The start always runs every trial (the held-out comparison
// needs its evaluation). Every step is a pure function of the trial results, which are
// bit-identical for any thread count, so the race is too.
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>

#include "tune/tuner_parts.h"

namespace uamc::tune::detail {

namespace {

std::vector<std::vector<double>> grid_candidates(const TuneSpec& spec) {
  const std::size_t d = spec.free.size();
  const auto p = static_cast<std::size_t>(spec.algorithm.grid_points);
  std::vector<std::vector<double>> out{spec.x0()};
  std::size_t total = 1;
  for (std::size_t j = 0; j < d; ++j) total *= p;
  const auto x0 = bits_of(spec.x0());
  for (std::size_t k = 0; k < total; ++k) {
    std::vector<double> x(d);
    std::size_t rest = k;
    for (std::size_t j = d; j-- > 0;) {
      x[j] = static_cast<double>(rest % p) / static_cast<double>(p - 1);
      rest /= p;
    }
    if (bits_of(x) != x0) out.push_back(std::move(x));
  }
  return out;
}

void append_trials(TrialSet& to, const TrialSet& more) {
  to.outcome.insert(to.outcome.end(), more.outcome.begin(), more.outcome.end());
  to.metrics.insert(to.metrics.end(), more.metrics.begin(), more.metrics.end());
}

struct RungRow {
  std::int64_t candidate, rung, n_trials, kept;
  double objective, max_violation;
};

void write_race(storage::H5File& f, const TuneSpec& spec, const RaceResult& r, const std::vector<std::vector<double>>& cands,
                const std::vector<RungRow>& rows) {
  const std::string g = "/racing";
  if (f.has(g)) f.remove(g);
  f.create_group(g);
  f.set_attr(g, "racing", static_cast<std::int8_t>(r.racing ? 1 : 0));
  f.set_attr(g, "candidates", r.candidates);
  f.set_attr(g, "trial_simulations", r.trial_simulations);
  f.set_attr(g, "full_trial_simulations", r.full_trial_simulations);
  f.set_attr(g, "grid_points", spec.algorithm.grid_points);
  if (r.racing) {
    f.set_attr(g, "first_trials", spec.racing.first_trials);
    f.set_attr(g, "eta", spec.racing.eta);
  }
  std::vector<std::string> names;
  for (const auto& fg : spec.free) names.push_back(fg.name);
  f.set_attr(g, "gain_names", names);
  std::vector<double> x;
  for (const auto& c : cands) x.insert(x.end(), c.begin(), c.end());
  f.write_array<double>(g + "/candidate_x", x.data(), storage::Dims{cands.size(), spec.free.size()},
                        {"1", "normalised coordinates of each candidate (row 0: the start; columns: gain_names)", "", ""});
  std::vector<std::int64_t> cand, rung, nt, kept;
  std::vector<double> obj, viol;
  for (const auto& row : rows) {
    cand.push_back(row.candidate);
    rung.push_back(row.rung);
    nt.push_back(row.n_trials);
    kept.push_back(row.kept);
    obj.push_back(row.objective);
    viol.push_back(row.max_violation);
  }
  f.write_array<std::int64_t>(g + "/candidate", cand, {"1", "candidate (row of candidate_x) evaluated at this rung", "", ""});
  f.write_array<std::int64_t>(g + "/rung", rung, {"1", "rung number", "", ""});
  f.write_array<std::int64_t>(g + "/n_trials", nt, {"1", "evaluation trials 0 .. n_trials - 1 the candidate had run at this rung", "", ""});
  f.write_array<std::int64_t>(g + "/kept", kept, {"1", "1: went on to the next rung (or finished); 0: dropped here", "", ""});
  std::string obj_unit = "1", viol_unit = "1";  // those of the /evaluations columns
  for (const auto& c : eval_columns(spec)) {
    if (c.name == "objective") obj_unit = c.meta.unit;
    if (c.name == "max_violation") viol_unit = c.meta.unit;
  }
  f.write_array<double>(g + "/objective", obj, {obj_unit, "objective on the rung's trials", "", ""});
  f.write_array<double>(g + "/max_violation", viol, {viol_unit, "max(0, every constraint) on the rung's trials", "", ""});
}

}  // namespace

void run_grid(storage::H5File& f, const TuneSpec& spec, const TuneOptions& opt, storage::AppendTable& table,
              const std::vector<Evaluation>& stored, TuneSummary& sum) {
  const int threads = opt.threads > 0 ? opt.threads : omp_get_max_threads();
  const auto cands = grid_candidates(spec);
  const std::size_t nc = cands.size();
  const std::int64_t n_all = spec.campaign.n_trials;
  RaceResult race;
  race.racing = spec.racing.enabled;
  race.candidates = static_cast<std::int64_t>(nc);
  race.full_trial_simulations = race.candidates * n_all;
  std::vector<TrialSet> have(nc);
  std::vector<double> wall(nc, 0.0);
  std::vector<EvalStats> value(nc);
  std::vector<RungRow> rows;
  const auto t_start = Clock::now();

  // Runs candidate c up to n trials; false when interrupted.
  auto extend = [&](std::size_t c, std::int64_t n) {
    const auto got = static_cast<std::int64_t>(have[c].size());
    if (got >= n) return true;
    const auto t0 = Clock::now();
    auto more = run_set(spec.campaign, spec, spec.gains_of(cands[c]), threads, opt.executor, opt.cancel, got, n - got);
    if (!more) return false;
    append_trials(have[c], *more);
    wall[c] += seconds_since(t0);
    race.trial_simulations += n - got;
    value[c] = evaluate_trials(spec, have[c]);
    return true;
  };
  auto interrupted = [&] {
    sum.interrupted = true;
    sum.stop_reason = "interrupted";
  };
  auto as_eval = [&](std::size_t c) {
    Evaluation e;
    e.x = cands[c];
    e.gains = spec.gains_of(cands[c]);
    e.value = value[c];
    e.feasible = value[c].max_violation() <= spec.algorithm.constraint_tol;
    return e;
  };

  std::vector<std::size_t> alive(nc);
  std::iota(alive.begin(), alive.end(), 0);
  std::int64_t n = race.racing ? spec.racing.first_trials : n_all;
  for (std::int64_t r = 0;; ++r) {
    for (std::size_t c : alive)
      if (!extend(c, n)) return interrupted();
    race.rungs.push_back({n, static_cast<std::int64_t>(alive.size())});
    std::vector<std::size_t> order = alive;
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return better(as_eval(a), as_eval(b)); });
    const std::size_t keep = n >= n_all ? order.size() : (order.size() + static_cast<std::size_t>(spec.racing.eta) - 1) / static_cast<std::size_t>(spec.racing.eta);
    for (std::size_t i = 0; i < order.size(); ++i)
      rows.push_back({static_cast<std::int64_t>(order[i]), r, n, i < keep ? 1 : 0, value[order[i]].objective, value[order[i]].max_violation()});
    if (opt.progress)
      std::fprintf(stderr, "tune: grid rung %lld: %zu candidates on %lld trials, %zu kept; %lld trials simulated, %.0f s\n",
                   static_cast<long long>(r), order.size(), static_cast<long long>(n), keep, static_cast<long long>(race.trial_simulations),
                   seconds_since(t_start));
    if (n >= n_all) break;
    order.resize(keep);
    std::sort(order.begin(), order.end());
    alive = order;
    n = alive.size() == 1 ? n_all : std::min(n_all, n * spec.racing.eta);
  }
  if (!extend(0, n_all)) return interrupted();  // the start: always every trial

  // The fully evaluated candidates, the start first, are the evaluations.
  for (std::size_t c = 0; c < nc; ++c) {
    if (static_cast<std::int64_t>(have[c].size()) != n_all) continue;
    Evaluation e = as_eval(c);
    e.index = static_cast<std::int64_t>(sum.evaluations.size());
    e.wall_time = wall[c];
    const auto k = static_cast<std::size_t>(e.index);
    if (k < stored.size()) {
      if (bits_of(stored[k].x) != bits_of(e.x) || stored[k].value.objective != e.value.objective)
        throw InputError(InputProblem{{opt.output, 0, 0}, "", "",
                                      "cannot resume: evaluation " + std::to_string(k) +
                                          " of the file differs from this run's (was the file written by another build?); start over with --overwrite"});
      e.reused = true;
      ++sum.reused;
    } else {
      append_eval(table, e);
      ++sum.ran;
    }
    sum.evaluations.push_back(e);
    if (sum.best < 0 || better(e, sum.evaluations[static_cast<std::size_t>(sum.best)])) sum.best = e.index;
    if (opt.on_evaluation) opt.on_evaluation(e.index);
  }
  sum.start_results.push_back(race.racing ? "racing" : "grid");
  sum.stop_reason = race.racing ? "racing complete" : "grid complete";
  write_race(f, spec, race, cands, rows);
  f.flush();
  sum.race = std::move(race);
}

}  // namespace uamc::tune::detail
