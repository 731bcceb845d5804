// The tail of a campaign is where â reaches its lower bound fastest: the 3-s moving-arm
// figure-8 of campaigns/worst3s.yaml with a light vehicle, where â falls from a_max to a_min
// in 0.17 s and arrives at about 100 1/s. There the default integration (ark4) once made its
// largest errors (4-5 % on rms_pos_err, and not smooth in the parameters): the projection
// clamped â with u held, and u̇ carried the boundary layer's stiff −(dâ/dt) u / â. The law now
// integrates â u (control/adaptive_backstepping.h). These tests fly worst3s's trial 735 (the
// largest rms_pos_err of its first 10,000 trials) and check the properties that failed.
#include <catch2/catch.hpp>

#include <cmath>
#include <memory>

#include "control/adaptive_backstepping.h"
#include "integrator_fixture.h"

using namespace uamc;
using namespace uamc::testing;

namespace {

Scenario trial_735(double mass = 1.681963995992765) {
  Scenario sc = paper("fig5_figure8_moving_arm", 3.0);
  sc.metrics.window_start = 0;
  sc.vehicle.mass = mass;
  sc.disturbance.force_W = Vec3(-0.24356987061686564, -0.04671274302575468, 0.41081477465716854);
  return sc;
}

double rms(const Scenario& sc) {
  TrialRunner runner;
  const TrialResult r = runner.run(sc);
  REQUIRE(r.outcome.code == Outcome::kSuccess);
  return r.metrics[metric_index("rms_pos_err")];
}

Scenario reference(Scenario sc) {  // RK4 at physics.dt / 8 on the same sample grid
  sc.physics.integrator = Integrator::kRk4;
  sc.physics.substeps = 8;
  return sc;
}

}  // namespace

TEST_CASE("where a_hat reaches its lower bound at 100 1/s the default integration agrees with RK4 at dt/8 on every metric",
          "[sim][integrator][tail]") {
  const Scenario sc = trial_735();
  TrialRunner runner;
  const TrialResult def = runner.run(sc), ref = runner.run(reference(sc));
  // The default was 4.7 % high here (1.9708 against 1.8823); the integration's own tolerance
  // (rtol 1e-5) and the sample grid's quadrature leave a few 1e-6.
  const double e = agreement(def, ref, "ark4 (default) against RK4 at dt/8");
  CHECK(e < 1e-3);
  CHECK(def.metrics[metric_index("a_hat_bound_fraction")] > 0);  // the projection engaged
}

TEST_CASE("the default integration is smooth in the vehicle mass where a_hat hits its bound",
          "[sim][integrator][tail]") {
  // Four masses 5e-5 kg apart: rms_pos_err jumped by 4 % between neighbours (1.8833, 1.9620,
  // 1.9692, 1.8833). Its true slope here is about -3 m/kg (dopri5 at rtol 1e-8), so
  // neighbours may differ by 1.5e-4 m; a jump of the old kind is 500 times that.
  double prev = rms(trial_735(1.68192));
  for (const double m : {1.68194, 1.68196, 1.68197}) {
    const double now = rms(trial_735(m));
    INFO("mass " << m << ": " << now << " after " << prev);
    CHECK(std::abs(now - prev) < 2e-4 * prev);
    prev = now;
  }
}

TEST_CASE("the projection maps a past-the-bound a_hat onto its bound and keeps the thrust integral a_hat u",
          "[control][projection]") {
  Scenario sc = trial_735();
  const std::unique_ptr<Controller> c = make_controller(sc.controller);
  REQUIRE(c->num_states() == AbcState::kSize);
  AbcState s;
  s.a_hat = 0.287;  // the overshoot the old loop clamped (a_min = 0.3)
  s.a_u = 13.53;    // m/s²
  double x[AbcState::kSize];
  s.pack(x);
  c->project(x);
  const AbcState p = AbcState::unpack(x);
  CHECK(p.a_hat == sc.controller.a_min);
  CHECK(p.a_u == s.a_u);
  CHECK(p.u() == Approx(13.53 / 0.3).epsilon(1e-15));  // 45.1 N, not the 47.1 N of â clamped with u held
}
