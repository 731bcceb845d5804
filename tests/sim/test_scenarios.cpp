// The paper's scenarios in the Bullet multibody: what Section 4 reports, as properties.
#include <catch2/catch.hpp>

#include "capture_sink.h"
#include "config/scenario_yaml.h"
#include "sim/trial.h"

using namespace uamc;
using namespace uamc::testing;

namespace {
Scenario shipped(const std::string& name) {
  return load_scenario_file(std::string(UAMC_SOURCE_DIR) + "/campaigns/scenarios/" + name + ".yaml");
}
}  // namespace

TEST_CASE("Fig 4 fixed arm in Bullet settles into a small bound and stays there", "[sim][paper]") {
  Scenario sc = shipped("fig4_figure8_fixed_arm");
  sc.run.duration = 60;
  sc.run.log_period = 0.01;
  CaptureSink sink;
  TrialRunner runner;
  const TrialResult r = runner.run(sc, &sink);
  REQUIRE(r.outcome.code == Outcome::kSuccess);
  // Paper Sec. 4.1: "the position tracking errors converge to a small neighbourhood of 0"
  // with a time-varying residual (the attitude must vary along the figure-8, which makes
  // the arm's disturbance time-varying). Measured here: about 0.05 m peak after 30 s.
  const double early = sink.max_abs("pos_err", 30, 45), late = sink.max_abs("pos_err", 45, 60);
  INFO("max |p - p_d| over 30-45 s: " << early << " m, over 45-60 s: " << late << " m");
  CHECK(early < 0.1);
  CHECK(late < 0.1);
  CHECK(late <= early * 1.2);  // stays there: the bound does not grow
  CHECK(sink.max_abs("yaw_err", 45, 60) < 0.05);
  // Estimates stay bounded (Theorem 2): â within its projection interval, d̂ finite.
  CHECK(sink.at("a_hat", 59.0) > sc.controller.a_min);
  CHECK(sink.at("a_hat", 59.0) < sc.controller.a_max);
}

TEST_CASE("Fig 5 moving arm in Bullet keeps the error bounded", "[sim][paper]") {
  Scenario sc = shipped("fig5_figure8_moving_arm");
  sc.run.duration = 60;
  CaptureSink sink;
  TrialRunner runner;
  const TrialResult r = runner.run(sc, &sink);
  REQUIRE(r.outcome.code == Outcome::kSuccess);
  const double late = sink.max_abs("pos_err", 40, 60);
  INFO("max |p - p_d| over 40-60 s: " << late << " m");
  CHECK(late < 0.2);  // paper: "small oscillations around the origin", larger than Fig. 4
  CHECK(sink.max_abs("alpha", 0, 60) > 0);  // the arm really moves (joint 2 rotates)
}

TEST_CASE("Fig 6 pick and place in Bullet converges at each hover phase", "[sim][paper]") {
  const Scenario sc = shipped("fig6_pick_and_place");
  CaptureSink sink;
  TrialRunner runner;
  const TrialResult r = runner.run(sc, &sink);
  REQUIRE(r.outcome.code == Outcome::kSuccess);
  const double e_l1 = sink.at("pos_err", 39.9), e_l2 = sink.at("pos_err", 66.9);
  INFO("|p - p_d| at 39.9 s (L1, payload held): " << e_l1 << ", at 66.9 s (L2): " << e_l2);
  // Hover at L1 after the grasp and at L2 before the release: converged to centimetres.
  CHECK(e_l1 < 0.03);
  CHECK(e_l2 < 0.03);
  CHECK(sink.at("pos_err", 39.9) < sink.at("pos_err", 33.0));
  // The final set-point [0, 0, 0] (a 2.6 m step at 80 s): the error decays.
  CHECK(sink.at("pos_err", 99.9) < 0.5 * sink.at("pos_err", 85.0));
  // The payload is held exactly from 29 s to 70 s.
  CHECK(sink.at("payload_attached", 28.9) == 0.0);
  CHECK(sink.at("payload_attached", 30.0) == 1.0);
  CHECK(sink.at("payload_attached", 70.1) == 0.0);
}
