// Every campaign checks its own numbers (`uamc run --verify K`, docs/CAMPAIGN.md,
// "Verifying the integration"): after the last trial, the K trials with the largest values
// of a headline metric and K others drawn at random are flown again under the reference
// integration (reference_integration below: fixed-step RK4 at physics.dt / 8 on the same
// sample grid, so the same model), and each metric's disagreement with the campaign's own
// value is stored next to the trial table. `uamc check` gates it (`verify_error(METRIC)`),
// the report shows it, `uamc worst` and `uamc rare` verify their answers the same way.
//
// The disagreement of metric m on trial i is |x_i − r_i| / max(|r_i|, floor_m), with r the
// reference value and floor_m = 1e-3 · max_j |r_j| over the verified trials (a relative
// error, except for values a thousand times below the metric's largest, where it is the
// absolute error in units of that largest value). A metric that is a fraction of the run
// (unit "1") has floor 1: its disagreement is the absolute difference, in units of the run
// (a saturation fraction of 0.0450 against 0.0455 disagrees by 5e-4). A trial whose outcome
// differs under the reference has disagreement +inf in every metric. One that fails under
// both with the same outcome is compared by its failure time (failure_time_gap): its metrics
// stop at different times and are not compared (NaN, left out of the largest).
#pragma once

#include <atomic>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "campaign/campaign.h"
#include "campaign/engine.h"
#include "storage/h5file.h"

namespace uamc {

/// The reference integration of a scenario: RK4 with 8 plant steps per physics.dt (8 times
/// the scenario's own substeps when it already steps with RK4), on the scenario's own sample
/// grid. Continuous-time loop: RK4 at physics.dt / 8 with the controller integrated with the
/// plant; sampled loop and sensors: the same sample grid, the plant at physics.dt / 8.
void reference_integration(Scenario& s);
/// What reference_integration does, for files and messages.
std::string reference_integration_text();

/// The disagreement of a value with its reference (header comment).
double verify_disagreement(double value, double reference, double floor);

/// Which trials are verified: the k largest values of `metric` among the successful trials
/// (the statistics' sample; NaN excluded; ties by index), then k others drawn at random from
/// every other done trial, failures included, by a generator seeded with `seed` (the
/// campaign's seed, so the choice is reproducible). `by[i]` is 0 for a largest value, 1 for a
/// random one.
struct VerifySelection {
  std::vector<std::int64_t> trials;
  std::vector<std::int8_t> by;
};
VerifySelection select_for_verification(const std::vector<double>& metric, const std::vector<std::uint8_t>& done,
                                        const std::vector<std::int32_t>& outcome, std::int64_t k, std::uint64_t seed);

struct VerifyOptions {
  std::int64_t k = 0;                  // 0: no verification
  std::string metric = "rms_pos_err";  // the headline metric the largest values are taken of
};

/// Flies the selection of every controller's table again under the reference and writes
/// each table's verification group (verify_group). Returns false when cancelled first (the
/// file is then left for a resume to redo it: a partial group is replaced).
bool verify_campaign(storage::H5File& f, const Campaign& c, const VerifyOptions& o, int threads,
                     const std::atomic<bool>* cancel);

/// The verification group next to a trial table: "/verify" for "/trials",
/// "/controllers/NAME/verify" for "/controllers/NAME/trials".
std::string verify_group(const std::string& trials_group);

/// A verification as stored.
struct Verification {
  std::string reference, metric;
  std::vector<std::int64_t> trials;
  std::vector<std::int8_t> by;
  std::vector<std::int32_t> outcome;                   // under the reference
  std::vector<double> failure_time_gap;                // |t - t_ref| (s) where both failed alike, else NaN
  std::vector<std::string> metric_names;               // sim/metrics.h order
  std::vector<std::vector<double>> reference_values;   // [metric][row]
  std::vector<std::vector<double>> disagreement;       // [metric][row]
  std::int64_t outcome_mismatches = 0;
  /// The largest disagreement of a metric over the verified trials (NaN: unknown metric).
  double max_disagreement(const std::string& metric) const;
};
/// What `uamc run --verify` prints of a verification: the selection, the outcome
/// mismatches, the headline metric's largest disagreement and the three largest of any metric.
std::vector<std::string> verification_lines(const Verification& v);
/// Those lines for every controller's table of a complete result file (a controller's name
/// first when the campaign names several).
std::vector<std::string> verification_summary(const std::string& path, const Campaign& c);

/// The verification of a trial table, if the file holds one. Throws DamagedFile when its
/// checksum does not match.
std::optional<Verification> read_verification(const storage::H5File& f, const std::string& trials_group);
/// True when the group's stored checksum matches its datasets (verify_result_file).
bool verification_intact(const storage::H5File& f, const std::string& group);

}  // namespace uamc
