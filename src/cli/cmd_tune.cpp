// `uamc tune`, `uamc worst` and `uamc rare`: the commands over the tune layer (gain tuning,
// the worst-case search and subset simulation). The campaign commands: commands.cpp.
#include <fstream>
#include <iostream>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "campaign/campaign.h"
#include "campaign/interrupt.h"
#include "cluster/mpi_runner.h"
#include "campaign/output_file.h"
#include "campaign/verify.h"
#include "cli/commands.h"
#include "cli/options.h"
#include "tune/mpi_tune.h"
#include "tune/tuner.h"
#include "tune/worst.h"

namespace uamc::cli {

void add_tune(CLI::App& app, Actions& actions, Cluster& cluster) {
  struct Opts {
    std::string file, out, scenario_out;
    bool overwrite = false, resume = false, quiet = false, no_lock = false;
    std::string threads;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* c = app.add_subcommand("tune", "Tune controller gains with NLopt over a campaign's trials, validate on held-out trials");
  c->add_option("tuning", o->file, "tuning file (YAML, docs/TUNE.md)")->required();
  c->add_option("-o,--output", o->out, "tuning file to write (HDF5, uamc-tune)")->required();
  c->add_option("--threads", o->threads, "OpenMP threads, 0 to 1024 (default 0: all cores)");
  c->add_flag("--overwrite", o->overwrite, "replace an existing output file");
  c->add_flag("--resume", o->resume, "continue an interrupted tuning from its .part file");
  c->add_flag("--no-lock", o->no_lock, "do not lock the output (docs/CLUSTER.md: only where no lock works)");
  c->add_flag("-q,--quiet", o->quiet, "no progress display");
  c->add_option("--export-scenario", o->scenario_out,
                "write the tuned gains, set into the held-out campaign's base scenario, as a scenario file `uamc sim` runs");
  actions[c] = [o, &cluster]() {
    cluster.refuse_unconnected_launch();
    // Under mpirun every rank loads the tuning; rank 0 tunes and the others run the trials
    // it distributes (tune/mpi_tune.h) until it is done.
    std::optional<tune::TuneSpec> loaded;
    std::exception_ptr err;
    int threads = 0;
    try {
      threads = option_threads(o->threads);
      check_output_path(o->out, {o->file});
      loaded.emplace(tune::load_tune_file(o->file));
      check_output_path(o->out, {o->file, loaded->campaign_file, loaded->campaign.scenario_file});
      if (!o->scenario_out.empty())
        check_output_path(o->scenario_out, {o->file, loaded->campaign_file, loaded->campaign.scenario_file}, "--export-scenario");
    } catch (...) {
      err = std::current_exception();
    }
    cluster.agree_or_throw(err);
    const tune::TuneSpec& spec = *loaded;
    install_interrupt_handlers();
    if (!cluster.is_root()) {
      tune::serve_tune(cluster, spec, threads, &interrupt_flag());
      return 0;
    }
    struct End {  // releases the serving ranks however rank 0 leaves
      Cluster& cluster;
      ~End() {
        try {
          cluster.end();
        } catch (...) {
        }
      }
    } end{cluster};
    // An existing export is refused before any tuning (replaced with --overwrite or --resume).
    std::optional<AtomicOutput> exported;
    if (!o->scenario_out.empty()) exported.emplace(o->scenario_out, o->overwrite || o->resume);
    tune::TuneOptions opt;
    opt.output = o->out;
    opt.overwrite = o->overwrite;
    opt.resume = o->resume;
    opt.lock = !o->no_lock;
    opt.threads = threads;
    opt.progress = !o->quiet;
    opt.executor = cluster.executor();  // over every rank under mpirun; empty: run_trials here
    opt.cancel = &interrupt_flag();
    const tune::TuneSummary s = tune::run_tune(spec, opt);
    if (s.interrupted || !s.complete) {
      std::cerr << "uamc: interrupted after " << s.evaluations.size() << " evaluations; they are in " << s.final_path
                << ". Resume with:\n  uamc tune " << shell_quote(o->file) << " -o " << shell_quote(o->out)
                << (o->threads.empty() ? "" : " --threads " + shell_quote(o->threads)) << (o->no_lock ? " --no-lock" : "") << " --resume\n";
      return 130;
    }
    std::cout << tune::format_report(spec, s) << "wrote " << s.final_path << " in " << s.wall_time << " s\n";
    if (exported) {
      {
        std::ofstream f(exported->temp_path());
        f << tune::tuned_scenario_text(spec, s);
        if (!f) throw std::runtime_error("cannot write " + exported->temp_path());
      }
      exported->commit();
      std::cout << "wrote " << o->scenario_out << " (run it: uamc sim " << o->scenario_out << " -o trace.h5)\n";
    }
    return 0;
  };
}

void add_worst(CLI::App& app, Actions& actions) {
  struct Opts {
    std::string campaign, out, metric = "rms_pos_err", method = "direct_l";
    std::string budget = "200", local_fraction = "0.25", seed = "1", threads;
    bool overwrite = false;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* c = app.add_subcommand("worst", "Search the worst case of a metric over a campaign's dispersion box (NLopt), "
                                            "write it as a scenario file; compare with Monte Carlo on the same budget");
  c->add_option("campaign", o->campaign, "campaign file (YAML)")->required();
  c->add_option("-o,--output", o->out, "scenario file to write (YAML; `uamc sim` replays it)")->required();
  c->add_option("--metric", o->metric, "metric to maximise (default rms_pos_err)");
  c->add_option("--budget", o->budget, "trials for the search, and for the Monte Carlo comparison, 4 to 10^6 (default 200)");
  c->add_option("--method", o->method, "global method: direct_l (default), crs2 or isres")
      ->check(CLI::IsMember({"direct_l", "crs2", "isres"}));
  c->add_option("--local-fraction", o->local_fraction, "share of the budget for the local refinement (BOBYQA), 0 to 0.9 (default 0.25)");
  c->add_option("--seed", o->seed, "seed of the randomised methods (crs2, isres), 0 to 2^64-1 (default 1)");
  c->add_option("--threads", o->threads, "OpenMP threads of the Monte Carlo comparison, 0 to 1024 (default 0: all cores)");
  c->add_flag("--overwrite", o->overwrite, "replace an existing output file");
  actions[c] = [o]() {
    tune::WorstOptions opt;
    opt.search.budget = option_integer("--budget", o->budget, 4, 1000000);
    opt.search.local_fraction = option_number("--local-fraction", o->local_fraction, 0.0, 0.9);
    opt.search.seed = option_seed("--seed", o->seed);
    opt.threads = option_threads(o->threads);
    check_output_path(o->out, {o->campaign});
    const Campaign camp = load_campaign(o->campaign);
    check_output_path(o->out, {o->campaign, camp.scenario_file});
    AtomicOutput out(o->out, o->overwrite);
    opt.metric = o->metric;
    opt.search.method = o->method == "crs2" ? tune::GlobalMethod::kCrs2 : o->method == "isres" ? tune::GlobalMethod::kIsres
                                                                                               : tune::GlobalMethod::kDirectL;
    install_interrupt_handlers();
    const tune::WorstResult r = tune::find_worst(camp, opt, &interrupt_flag());
    if (interrupt_flag().load()) {
      std::cerr << "uamc: interrupted; nothing written\n";
      return 130;
    }
    {
      std::ofstream f(out.temp_path());
      f << tune::worst_scenario_text(camp, opt, r);
      if (!f) throw std::runtime_error("cannot write " + out.temp_path());
    }
    out.commit();
    std::cout << "worst case of " << o->metric << " (" << o->method << " + BOBYQA, " << r.search.evaluations_global << " + "
              << r.search.evaluations_local << " trials): score " << r.search.value << ", outcome "
              << outcome_name(r.trial.outcome.code) << ", " << o->metric << " = " << r.trial.metrics[metric_index(o->metric)]
              << '\n' << tune::worst_comparison(opt, r) << '\n';
    for (std::size_t i = 0; i < r.params.size(); ++i) std::cout << "  " << r.param_names[i] << " = " << r.params[i] << '\n';
    std::cout << "wrote " << o->out << " (replay: uamc sim " << o->out << " -o trace.h5)\n";
    return 0;
  };
}

void add_rare(CLI::App& app, Actions& actions) {
  struct Opts {
    std::string campaign, metric = "rms_pos_err";
    std::string threshold, p0 = "0.1", n = "1000", seed = "1", threads, verify = "10";
  };
  auto o = std::make_shared<Opts>();
  CLI::App* c = app.add_subcommand("rare", "Estimate a small failure probability (trial failure or metric > threshold) "
                                           "over a campaign's dispersions by subset simulation");
  c->add_option("campaign", o->campaign, "campaign file (YAML)")->required();
  c->add_option("--metric", o->metric, "metric of the failure criterion (default rms_pos_err)");
  c->add_option("--threshold", o->threshold, "a trial fails when it fails or its metric exceeds this (a finite number)")->required();
  c->add_option("--n-per-level", o->n, "samples per level, 100 to 10^7 (default 1000)");
  c->add_option("--p0", o->p0, "level probability: 0.1 (default), 0.2, 0.25 or 0.5");
  c->add_option("--seed", o->seed, "seed of the sampler, 0 to 2^64-1 (default 1)");
  c->add_option("--threads", o->threads, "OpenMP threads, 0 to 1024 (default 0: all cores)");
  c->add_option("--verify", o->verify,
                "points flown again under the reference integration: K nearest the failure boundary and K at random, "
                "0 to 100000 (default 10; 0 = none)");
  actions[c] = [o]() {
    tune::RareOptions opt;
    const double inf = std::numeric_limits<double>::infinity();
    opt.threshold = option_number("--threshold", o->threshold, -inf, inf);
    opt.subset.n_per_level = option_integer("--n-per-level", o->n, 100, 10000000);
    opt.subset.p0 = option_choice("--p0", o->p0, {0.1, 0.2, 0.25, 0.5});
    opt.subset.seed = option_seed("--seed", o->seed);
    opt.verify = option_integer("--verify", o->verify, 0, 100000);
    opt.threads = option_threads(o->threads);
    const Campaign camp = load_campaign(o->campaign);
    opt.metric = o->metric;
    install_interrupt_handlers();
    tune::RareVerification ver;
    const SubsetResult r = tune::rare_failure(camp, opt, &interrupt_flag(), &ver);
    if (interrupt_flag().load()) {
      std::cerr << "uamc: interrupted\n";
      return 130;
    }
    std::cout.precision(4);
    std::cout << "p_fail = " << r.p_fail << " (CoV " << r.cov << ", subset simulation: " << r.thresholds.size()
              << " levels, " << r.evaluations << " trials)" << (r.reached ? "" : "; WARNING: the last level did not reach failure") << '\n';
    if (r.reached) {  // stats/subset_simulation.h: log-normal with the fully correlated CoV bound
      const SubsetInterval iv = subset_interval(r, 0.95);
      std::cout << "  95 % confidence interval [" << iv.lower << ", " << iv.upper << "] (CoV bound " << r.cov_bound
                << " with fully correlated levels)\n";
    } else {
      std::cout << "  no confidence interval: the levels did not reach failure, so p_fail is not estimated\n";
    }
    std::cout << "  level thresholds of " << o->threshold << " - " << o->metric << ":";
    for (double b : r.thresholds) std::cout << ' ' << b;
    std::cout << '\n';
    if (ver.points > 0)
      std::cout << "  verified " << ver.points << " points (" << ver.nearest << " nearest the failure boundary, the rest at "
                << "random) under " << reference_integration_text() << ": " << ver.flips << " change class, largest "
                << o->metric << " disagreement " << ver.max_metric_disagreement << '\n';
    return 0;
  };
}

}  // namespace uamc::cli
