// `mpirun -np N uamc tune`: rank 0 runs the tuner (NLopt, the tuning file, progress); each
// candidate's trials, and the held-out trials, are distributed over all ranks by
// TuneOptions::executor (Cluster::executor, cluster/mpi_runner.h) with trial_job's
// payload. The other ranks serve: they rebuild each job from its payload (which campaign of
// the tuning, the candidate's gains, bit-exact) and run the trials rank 0 hands them. In the non-MPI build this is the single-process path.
#pragma once

#include <atomic>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "cluster/mpi_runner.h"
#include "tune/gains.h"
#include "tune/tune_spec.h"

namespace uamc::tune {

/// A job's payload: which campaign of the tuning (`kind`) and the candidate's gains, bit-exact.
inline std::string encode_job(std::int32_t kind, const std::vector<double>& values) {
  std::string s(sizeof kind + values.size() * sizeof(double), '\0');
  std::memcpy(s.data(), &kind, sizeof kind);
  if (!values.empty()) std::memcpy(s.data() + sizeof kind, values.data(), values.size() * sizeof(double));
  return s;
}
inline void decode_job(const std::string& payload, std::int32_t& kind, std::vector<double>& values) {
  kind = -1;
  values.clear();
  if (payload.size() < sizeof kind) return;
  std::memcpy(&kind, payload.data(), sizeof kind);
  values.resize((payload.size() - sizeof kind) / sizeof(double));
  if (!values.empty()) std::memcpy(values.data(), payload.data() + sizeof kind, values.size() * sizeof(double));
}

/// The payload of a job running `gains` on campaign `c` of the tuning (its evaluation or its
/// held-out campaign): ScenarioChange::payload of the job.
inline std::string trial_job(const TuneSpec& spec, const Campaign& c, const std::vector<double>& gains) {
  const int kind = &c == &spec.campaign ? 0 : spec.heldout_campaign && &c == &*spec.heldout_campaign ? 1 : -1;
  if (kind < 0) throw std::logic_error("trial_job: the campaign is neither the tuning's evaluation nor its held-out campaign");
  return encode_job(kind, gains);
}

/// Ranks other than 0: runs the tuning's trial jobs until rank 0 calls Cluster::end().
inline void serve_tune(Cluster& cluster, const TuneSpec& spec, int threads, const std::atomic<bool>* cancel) {
  std::vector<double> gains;
  cluster.serve(
      [&spec, &gains](const std::string& payload) {
        std::int32_t kind = -1;
        decode_job(payload, kind, gains);
        const Campaign* c = kind == 0 ? &spec.campaign : kind == 1 && spec.heldout_campaign ? &*spec.heldout_campaign : nullptr;
        if (!c || gains.size() != spec.free.size()) throw std::runtime_error("unknown tuning job");
        return DistributedJob{c, [&spec, g = gains](Scenario& s) { apply_gains(spec.free, g, s); }};
      },
      threads, cancel);
}

}  // namespace uamc::tune
