// step() must not allocate: a campaign runs millions of steps per thread. Counts every
// global operator new and every Bullet allocation (btAlignedAlloc goes through the custom
// allocator installed here) during steady-state stepping. Also a hidden timing benchmark.
#include <catch2/catch.hpp>

#include <LinearMath/btAlignedAllocator.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <new>

#include "plant/bullet_plant.h"
#include "plant/nominal_plant.h"
#include "plant_test_util.h"

namespace {
std::atomic<long> g_allocations{0};

void* counting_bullet_alloc(size_t size) {
  ++g_allocations;
  return std::malloc(size);
}
void counting_bullet_free(void* p) { std::free(p); }
}  // namespace

// Counting replacements of the global allocation functions (the whole test binary uses them).
void* operator new(std::size_t size) {
  ++g_allocations;
  if (void* p = std::malloc(size ? size : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return operator new(size); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  ++g_allocations;
  return std::malloc(size ? size : 1);
}
void* operator new[](std::size_t size, const std::nothrow_t& t) noexcept {
  return operator new(size, t);
}
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

using namespace uamc;
using namespace uamc::test;

namespace {

PlantInput busy_input(int k) {
  PlantInput in;
  in.u = 19.0 + 0.1 * (k % 7);
  in.tau_B = Vec3(0.01, -0.02, 0.005);
  in.joint_torque = Vec2(0.03, -0.02 * (k % 3));
  in.force_ext_W = Vec3(0.3, 0.3, 0.3);
  in.torque_ext_B = Vec3(0.02, -0.01, 0.01);
  return in;
}

}  // namespace

TEST_CASE("Plant step performs no heap allocation after the first step", "[plant][performance]") {
  btAlignedAllocSetCustom(counting_bullet_alloc, counting_bullet_free);
  for (const auto integ : {Integrator::kRk4, Integrator::kSemiImplicitEuler}) {
    Scenario s = base_scenario(true, true);
    s.physics.integrator = integ;
    BulletPlant plant;
    plant.reset(s, Vec2(0.3, 0.2), Vec2::Zero());
    plant.step(busy_input(0), 5e-4);  // first step sizes the scratch buffers
    const long before = g_allocations.load();
    for (int k = 1; k < 2000; ++k) {
      plant.step(busy_input(k), 5e-4);
      if (k == 1000) plant.set_payload_attached(true);
    }
    const long during = g_allocations.load() - before;
    INFO("integrator " << static_cast<int>(integ) << ": " << during << " allocations");
    REQUIRE(during == 0);
    // A second reset to the same topology reuses everything too.
    const long before_reset = g_allocations.load();
    plant.reset(s, Vec2::Zero(), Vec2::Zero());
    for (int k = 0; k < 100; ++k) plant.step(busy_input(k), 5e-4);
    REQUIRE(g_allocations.load() - before_reset == 0);
  }
  NominalPlant nominal;
  nominal.reset(base_scenario(true, true), Vec2::Zero(), Vec2::Zero());
  const long before = g_allocations.load();
  for (int k = 0; k < 1000; ++k) nominal.step(busy_input(k), 5e-4);
  REQUIRE(g_allocations.load() - before == 0);
}

TEST_CASE("Step timing benchmark", "[.][benchmark]") {
  struct Case {
    const char* name;
    bool nominal;
    Integrator integ;
    bool arm;
  };
  for (const Case c : {Case{"Bullet RK4, arm", false, Integrator::kRk4, true},
                       Case{"Bullet semi-implicit, arm", false,
                            Integrator::kSemiImplicitEuler, true},
                       Case{"Bullet RK4, no arm", false, Integrator::kRk4, false},
                       Case{"Nominal RK4", true, Integrator::kRk4, false}}) {
    Scenario s = base_scenario(c.arm, true);
    s.physics.integrator = c.integ;
    std::unique_ptr<Plant> plant = make_plant(c.nominal ? PlantKind::kNominal : PlantKind::kBullet);
    plant->reset(s, Vec2(0.3, 0.2), Vec2::Zero());
    const int n = 200000;
    double sink = 0;
    const auto t0 = std::chrono::steady_clock::now();
    for (int k = 0; k < n; ++k) {
      plant->step(busy_input(k), 5e-4);
      if ((k & 1023) == 0) {
        sink += plant->state().p_W.z();
        plant->reset(s, Vec2(0.3, 0.2), Vec2::Zero());  // keep the state bounded
      }
    }
    const auto t1 = std::chrono::steady_clock::now();
    const double us = std::chrono::duration<double, std::micro>(t1 - t0).count() / n;
    std::printf("%-28s %8.3f us/step  (checksum %g)\n", c.name, us, sink);
  }
}
