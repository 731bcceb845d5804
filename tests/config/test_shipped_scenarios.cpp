// The scenario files shipped in campaigns/scenarios/ parse and hold the paper's values
// (Tables 1-4, SCENARIOS.md, ERRATA.md).
#include <catch2/catch.hpp>

#include <filesystem>

#include "config/scenario_yaml.h"

using namespace uamc;

namespace {

const std::string kDir = std::string(UAMC_SOURCE_DIR) + "/campaigns/scenarios/";

Scenario load(const std::string& rel) { return load_scenario_file(kDir + rel); }

constexpr double kTol = 1e-15;

void check_table3_gains(const ControllerParams& c) {
  CHECK(c.k1 == 0.4);
  CHECK(c.k2 == 0.5);
  CHECK(c.k3 == 0.5);
  CHECK(c.k_df == 1.0);
  CHECK(c.lambda == 3.0);
  CHECK(c.k_dtau == 5.0);
  CHECK(c.k_psi == 1.0);
}

void check_paper_figure8(const Scenario& s) {
  CHECK(s.reference.kind == kind_id<Figure8>);
  CHECK(s.reference.get<Figure8Params>().period == 10.0);
  CHECK(s.reference.get<Figure8Params>().ax == 1.5);
  CHECK(s.reference.get<Figure8Params>().ay == 1.0);
  CHECK(s.reference.get<Figure8Params>().centre == Vec3(0, 0, -1));
  CHECK(s.reference.get<Figure8Params>().yaw_amplitude == Approx(0.75 * kPi).epsilon(kTol));
  CHECK(s.initial.p_W == Vec3(-2, 2, 0));
  CHECK(s.initial.v_W == Vec3::Zero());
  CHECK(s.initial.w_B == Vec3::Zero());
}

}  // namespace

TEST_CASE("Every shipped scenario file parses and re-emits to the same scenario", "[config][shipped]") {
  int count = 0;
  for (const auto& e : std::filesystem::recursive_directory_iterator(kDir)) {
    if (e.path().extension() != ".yaml") continue;
    INFO(e.path().string());
    Scenario s;
    REQUIRE_NOTHROW(s = load_scenario_file(e.path().string()));
    CHECK(s.name == e.path().stem().string());
    CHECK(differing_fields(s, parse_scenario(YAML::Load(emit_scenario(s)), "")).empty());
    ++count;
  }
  CHECK(count >= 6);  // the six of the paper, ERRATA.md and the MATLAB files
}

TEST_CASE("The Fig. 4 scenario has the paper's parameters", "[config][shipped]") {
  const Scenario s = load("fig4_figure8_fixed_arm.yaml");
  CHECK(s.vehicle.mass == 1.6);
  CHECK(s.vehicle.inertia_B == Mat3(Vec3(0.03, 0.03, 0.05).asDiagonal()));
  CHECK(total_mass(s.vehicle) == Approx(1.9).epsilon(kTol));
  CHECK(s.vehicle.arm.links[1].length == 0.3);
  CHECK(s.disturbance.force_W == Vec3(0.3, 0.3, 0.3));
  CHECK(s.disturbance.torque_B == Vec3::Zero());
  check_paper_figure8(s);
  check_table3_gains(s.controller);
  CHECK(s.controller.k4 == 7.0);
  CHECK(s.controller.gamma == Vec6::Constant(0.001));
  CHECK(s.controller.a_hat0 == 1.0 / (0.7 * 1.9));
  CHECK(s.controller.J_v_hat0.isApprox(0.6 * (Vec6() << 0.03, 0.03, 0.05, 0, 0, 0).finished(), kTol));
  CHECK(s.controller.u0 == Approx(1.9 * 9.81).epsilon(kTol));
  CHECK(s.arm_motion.kind == ArmMotionKind::kFixed);
  CHECK(s.arm_motion.fixed == Vec2::Zero());
  CHECK(s.physics.plant == PlantKind::kBullet);
  CHECK(s.run.duration == 100.0);
}

TEST_CASE("The Fig. 5 scenario differs from Fig. 4 only in the arm motion", "[config][shipped]") {
  const Scenario s4 = load("fig4_figure8_fixed_arm.yaml");
  const Scenario s5 = load("fig5_figure8_moving_arm.yaml");
  CHECK(s5.arm_motion.kind == ArmMotionKind::kSinusoid);
  CHECK(s5.arm_motion.amplitude(0) == Approx(kPi / 3).epsilon(kTol));
  CHECK(s5.arm_motion.frequency(0) == 0.5);  // sin(π t)
  CHECK(s5.arm_motion.rate(1) == Approx(1.5 * kPi).epsilon(kTol));
  CHECK(s5.arm_motion.amplitude(1) == 0.0);
  CHECK(s5.arm_motion.rate(0) == 0.0);
  CHECK(differing_fields(s4, s5) == std::vector<std::string>{"name", "arm_motion.kind",
                                                             "arm_motion.amplitude",
                                                             "arm_motion.frequency",
                                                             "arm_motion.rate"});
}

TEST_CASE("The Fig. 6 scenario follows Table 4 without a constant disturbance", "[config][shipped]") {
  const Scenario s = load("fig6_pick_and_place.yaml");
  CHECK(s.reference.kind == kind_id<PickPlace>);
  CHECK(s.arm_motion.kind == ArmMotionKind::kPickPlace);
  CHECK(s.disturbance.force_W == Vec3::Zero());
  const auto& p = s.reference.get<PickPlaceParams>();
  CHECK(p.location1 == Vec3(1.4379, 2.0, -1.4121));
  CHECK(p.location2 == Vec3(-2.0, -1.4379, -0.9121));
  CHECK(p.yaw2 == Approx(-kPi / 2).epsilon(kTol));
  CHECK(p.t_grasp == 29.0);
  CHECK(p.t_release == 70.0);
  CHECK(p.t_final == 80.0);
  CHECK(p.arm_home(0) == Approx(-kPi / 4).epsilon(kTol));
  CHECK(p.arm_home(1) == Approx(0.75 * kPi).epsilon(kTol));
  CHECK(s.payload.mass == 0.1);
  CHECK(s.payload.size == 0.1);
  check_table3_gains(s.controller);
  CHECK(s.run.duration == 100.0);
  // Table 4 as written equals the defaults of scenario.h.
  Scenario table4;
  table4.reference = s.reference;
  table4.reference.kind = kind_id<Figure8>;
  CHECK(differing_fields(Scenario{}, table4).empty());
}

TEST_CASE("The nominal scenario matches the ERRATA reference run", "[config][shipped]") {
  const Scenario s = load("nominal_figure8.yaml");
  CHECK(s.physics.plant == PlantKind::kNominal);
  CHECK(s.physics.nominal.lump_arm_mass);
  CHECK(total_mass(s.vehicle) == Approx(1.9).epsilon(kTol));  // m of model (4)
  CHECK(s.physics.nominal.use_vehicle_inertia);
  CHECK(s.vehicle.inertia_B == Mat3(Vec3(0.03, 0.03, 0.05).asDiagonal()));
  CHECK(s.disturbance.force_W == Vec3(0.3, 0.3, 0.3));
  CHECK(s.disturbance.torque_B == Vec3(0.02, -0.01, 0.01));
  CHECK(s.controller.project_a_hat);
  CHECK(s.controller.a_min == 0.3);
  CHECK(s.controller.a_max == 2.0);
  CHECK(s.controller.omega_d_dot == OmegaDotMode::kExact);
  check_paper_figure8(s);
  CHECK(s.run.duration == 20.0);
}

TEST_CASE("The MATLAB variants use the authors' script values", "[config][shipped]") {
  const Scenario s4 = load("matlab/fig4_figure8_fixed_arm_matlab.yaml");
  const Scenario s5 = load("matlab/fig5_figure8_moving_arm_matlab.yaml");
  for (const Scenario* s : {&s4, &s5}) {
    CHECK(s->controller.k4 == 12.0);
    CHECK(s->controller.gamma == Vec6::Constant(0.01));
    check_table3_gains(s->controller);
    CHECK(s->vehicle.mass == 1.8);
    CHECK(s->vehicle.inertia_B.diagonal() == Vec3(0.0169572, 0.0169572, 0.0338078));
    CHECK(s->disturbance.force_W.isApprox(1.8 * Vec3(0.2, 0.2, 0.2), kTol));
    CHECK(s->disturbance.torque_B == Vec3(0.2, 0.2, 0.2));
    CHECK(s->controller.a_hat0 == Approx(1.0 / (0.7 * 1.8)).epsilon(kTol));
    check_paper_figure8(*s);
  }
  CHECK(s5.arm_motion.rate(1) == 5.0);
  CHECK(s5.arm_motion.amplitude(0) == Approx(kPi / 3).epsilon(kTol));
}
