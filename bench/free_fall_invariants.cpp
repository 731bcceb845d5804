// The invariants of a free fall under a closed-loop integrator: the moving-arm vehicle of
// Fig. 5 with its commands clamped to zero (thrust and torque limits 1e-12) and its joints
// free (joint loop gains 0), the arm started fast, gravity the only external force. The
// angular momentum about the system's CoM and the energy (kinetic + potential) are then
// constant in the model; this prints how far each integrator's trajectory drifts from them
// (the energy's drift relative to the largest kinetic energy of the run: E itself may be near 0).
//   build/ci/bench/uamc_free_fall_invariants [DURATION_S] [INTEGRATOR ...]
// (default 5 s; auto and rk4). The invariants are recomputed from the trace (every sample)
// by a second plant reset to each logged state.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "common/math.h"
#include "config/scenario_yaml.h"
#include "plant/plant.h"
#include "sim/trace_sink.h"
#include "sim/trial.h"

using namespace uamc;

namespace {

struct Rows final : TraceSink {
  std::vector<SignalSpec> specs;
  std::vector<std::vector<double>> rows;
  int width = 0;
  void begin(const std::vector<SignalSpec>& s) override {
    specs = s;
    width = 0;
    for (const auto& x : s) width += x.width;
  }
  void append(const double* row) override { rows.emplace_back(row, row + width); }
  void end() override {}
  int offset(const std::string& name) const {
    int o = 0;
    for (const auto& x : specs) {
      if (x.name == name) return o;
      o += x.width;
    }
    return -1;
  }
};

Scenario free_fall(double duration) {
  Scenario sc = load_scenario_file(std::string(UAMC_SOURCE_DIR) + "/campaigns/scenarios/fig5_figure8_moving_arm.yaml");
  sc.run.duration = duration;
  sc.run.log_period = 0;  // every sample
  sc.vehicle.thrust_min = 0;
  sc.vehicle.thrust_max = 1e-12;
  sc.vehicle.torque_max = 1e-12;
  sc.joints.kp.setZero();
  sc.joints.kd.setZero();
  sc.joints.ki.setZero();
  sc.joints.kff.setZero();
  sc.disturbance.force_W.setZero();
  sc.initial.alpha_from_reference = false;
  sc.initial.alpha = Vec2(0.3, 0.0);
  sc.initial.alpha_dot = Vec2(4.0, 8.0);  // rad/s
  sc.metrics.max_tilt = kPi;              // the vehicle tumbles: no tilt failure
  sc.metrics.max_position_error = 1e9;
  sc.metrics.max_a_hat_bound_time = 1e9;
  return sc;
}

}  // namespace

int main(int argc, char** argv) {
  const double T = argc > 1 ? std::atof(argv[1]) : 5.0;
  std::vector<std::string> integrators;
  for (int i = 2; i < argc; ++i) integrators.push_back(argv[i]);
  if (integrators.empty()) integrators = {"auto", "rk4"};
  std::printf("| integrator | samples | max |L - L0| / |L0| (about the CoM) | max |E - E0| / max KE |\n|---|---|---|---|\n");
  for (const std::string& name : integrators) {
    Scenario sc = free_fall(T);
    sc.physics.integrator = name == "rk4" ? Integrator::kRk4 : name == "dopri5" ? Integrator::kDopri5
                            : name == "ark4" ? Integrator::kArk4 : Integrator::kAuto;
    TrialRunner runner;
    Rows rows;
    const TrialResult r = runner.run(sc, &rows);
    if (r.outcome.code != Outcome::kSuccess) {
      std::printf("| %s | the trial ended early: %s |\n", name.c_str(), r.outcome.reason.c_str());
      continue;
    }
    const int op = rows.offset("p"), ov = rows.offset("v"), oq = rows.offset("quat"), ow = rows.offset("w"),
              oa = rows.offset("alpha"), oad = rows.offset("alpha_dot");
    std::unique_ptr<Plant> plant = make_plant(PlantKind::kBullet);
    double L0n = 0, E0 = 0, dL = 0, dE = 0, ke_max = 0;
    Vec3 L0 = Vec3::Zero();
    for (std::size_t k = 0; k < rows.rows.size(); ++k) {
      const double* x = rows.rows[k].data();
      Scenario s = sc;
      s.initial.p_W = Vec3(x[op], x[op + 1], x[op + 2]);
      s.initial.v_W = Vec3(x[ov], x[ov + 1], x[ov + 2]);
      const Mat3 R = Quat(x[oq], x[oq + 1], x[oq + 2], x[oq + 3]).normalized().toRotationMatrix();
      s.initial.rpy = euler_zyx(R);
      s.initial.w_B = Vec3(x[ow], x[ow + 1], x[ow + 2]);
      plant->reset(s, Vec2(x[oa], x[oa + 1]), Vec2(x[oad], x[oad + 1]));
      const PlantInvariants inv = plant->invariants();
      // About the CoM: L_W − m c × v_c, with v_c = P / m.
      const Vec3 L = inv.angular_momentum_W - inv.com_W.cross(inv.linear_momentum_W);
      const double E = inv.kinetic_energy + inv.potential_energy;
      if (k == 0) {
        L0 = L;
        L0n = L.norm();
        E0 = E;
      }
      dL = std::max(dL, (L - L0).norm() / L0n);
      dE = std::max(dE, std::abs(E - E0));
      ke_max = std::max(ke_max, inv.kinetic_energy);
    }
    std::printf("| %s | %zu | %.2e | %.2e |\n", name.c_str(), rows.rows.size(), dL, dE / ke_max);
  }
  return 0;
}
