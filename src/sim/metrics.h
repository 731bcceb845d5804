// Per-trial metrics (definitions in docs/FORMAT.md, "Per-trial metrics").
#pragma once

#include <array>
#include <string_view>

#include "model/scenario.h"

namespace uamc {

struct MetricDef {
  const char* name;
  const char* unit;
  const char* description;
};

inline constexpr std::array<MetricDef, 21> kMetricDefs = {{
    {"rms_pos_err", "m", "RMS of |p - p_d| over the metric window"},
    {"max_pos_err", "m", "max |p - p_d| over the metric window"},
    {"final_pos_err", "m", "|p - p_d| at the last step"},
    {"rms_yaw_err", "rad", "RMS of wrap(psi - psi_d) over the metric window"},
    {"max_yaw_err", "rad", "max |wrap(psi - psi_d)| over the metric window"},
    {"settling_time", "s", "first time after which the normalised error stays below settle_fraction"},
    {"effort_thrust", "N^2 s", "integral of u^2 over the run"},
    {"effort_torque", "N^2 m^2 s", "integral of |tau|^2 over the run"},
    {"max_tilt", "rad", "max angle between b3 and e3"},
    {"thrust_limit_fraction", "1", "fraction of the run with the thrust command clamped"},
    {"a_hat_bound_fraction", "1", "fraction of the run with a_hat at a projection bound"},
    {"max_joint_err", "rad", "max |alpha - alpha_d| over both joints"},
    {"sim_time", "s", "simulated time reached"},
    // Actuators (scenario section `actuators`; all 0 when it is off).
    {"rotor1_saturation_fraction", "1", "fraction of the run with rotor 1's demand outside [f_min, f_max]"},
    {"rotor2_saturation_fraction", "1", "fraction of the run with rotor 2's demand outside [f_min, f_max]"},
    {"rotor3_saturation_fraction", "1", "fraction of the run with rotor 3's demand outside [f_min, f_max]"},
    {"rotor4_saturation_fraction", "1", "fraction of the run with rotor 4's demand outside [f_min, f_max]"},
    {"max_rotor_cmd", "N", "peak rotor thrust demand A^-1 [u, tau] of the mixer before saturation"},
    {"rms_alloc_err_thrust", "N", "RMS over the run of |u_cmd - u_alloc| (commanded vs allocated thrust)"},
    {"rms_alloc_err_torque", "N m", "RMS over the run of |tau_cmd - tau_alloc| (commanded vs allocated torque)"},
    // The theorem's assumptions
    {"a_outside_bounds", "1", "1 when the true a = 1/m lies outside [a_min, a_max] at some time of the run"},
}};
inline constexpr int kNumMetrics = static_cast<int>(kMetricDefs.size());

/// Index of a metric by name, or -1.
int metric_index(std::string_view name);

struct TrialMetrics {
  std::array<double, kNumMetrics> values{};
  double& operator[](int i) { return values[i]; }
  double operator[](int i) const { return values[i]; }
};

/// Accumulates the metrics step by step (every physics step counts).
class MetricsAccumulator {
 public:
  /// `p_scale`, `psi_scale`: max ‖p_d‖ and max |ψ_d| over the run, normalising e(t).
  void reset(const MetricsParams& m, double duration, double p_scale, double psi_scale);
  void add(double t, double dt, double pos_err, double yaw_err, double u, double tau_sq, double tilt,
           bool thrust_clamped, bool a_hat_at_bound, double joint_err);
  /// Actuator step: per-rotor saturation flags, the peak demand, and the squared thrust and
  /// torque allocation errors (only called when the actuators are on).
  void add_actuators(double dt, const std::array<bool, 4>& saturated, double max_demand, double err_u_sq,
                     double err_tau_sq);
  /// Marks the run as outside the theorem's assumption a in [a_min, a_max].
  void set_a_outside_bounds() { a_outside_ = true; }
  TrialMetrics finish(double t_end) const;

 private:
  MetricsParams p_;
  double duration_ = 0, window_end_ = 0, p_scale_ = 1, psi_scale_ = 0;
  double sum_e2_ = 0, sum_y2_ = 0, window_time_ = 0, max_e_ = 0, max_y_ = 0, last_e_ = 0;
  double effort_u_ = 0, effort_tau_ = 0, max_tilt_ = 0, clamp_time_ = 0, bound_time_ = 0, max_joint_ = 0;
  double last_unsettled_ = 0, total_time_ = 0;
  std::array<double, 4> sat_time_{};
  double max_rotor_cmd_ = 0, alloc_err_u_ = 0, alloc_err_tau_ = 0;
  bool a_outside_ = false;
};

}  // namespace uamc
