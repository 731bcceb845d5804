// Plants share no mutable state: trials on different threads give the same bits as the same
// trials run one after the other (the campaign's determinism rests on it).
#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <thread>
#include <vector>

#include "plant/bullet_plant.h"
#include "plant_test_util.h"

using namespace uamc;
using namespace uamc::test;

namespace {

PlantState run_trial(int trial) {
  Scenario s = base_scenario(true, trial % 2 == 0);
  s.vehicle.mass = 1.5 + 0.05 * trial;
  s.physics.integrator = trial % 3 == 0 ? Integrator::kSemiImplicitEuler
                                        : Integrator::kRk4;
  s.initial.w_B = Vec3(0.1 * trial, -0.2, 0.3);
  BulletPlant plant;
  plant.reset(s, Vec2(0.1 * trial, -0.2), Vec2::Zero());
  for (int k = 0; k < 2000; ++k) {
    PlantInput in;
    in.u = 18.0 + std::sin(0.01 * k);
    in.tau_B = Vec3(0.01, -0.01 * trial, 0.002);
    in.joint_torque = Vec2(0.02 * std::cos(0.02 * k), -0.01);
    if (k == 1000) plant.set_payload_attached(true);
    plant.step(in, 5e-4);
  }
  return plant.state();
}

}  // namespace

TEST_CASE("Bullet plants stepped concurrently on threads give the same bits as sequential runs",
          "[plant][determinism]") {
  constexpr int kTrials = 8;
  std::array<PlantState, kTrials> sequential, parallel;
  for (int i = 0; i < kTrials; ++i) sequential[i] = run_trial(i);
  std::vector<std::thread> threads;
  for (int i = 0; i < kTrials; ++i)
    threads.emplace_back([i, &parallel] { parallel[i] = run_trial(i); });
  for (auto& t : threads) t.join();
  for (int i = 0; i < kTrials; ++i) {
    INFO("trial " << i);
    REQUIRE(parallel[i].p_W == sequential[i].p_W);
    REQUIRE(parallel[i].R_WB == sequential[i].R_WB);
    REQUIRE(parallel[i].w_B == sequential[i].w_B);
    REQUIRE(parallel[i].alpha == sequential[i].alpha);
  }
}
