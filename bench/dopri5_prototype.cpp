#include "dopri5_prototype.h"

#include <cmath>
#include <cstdio>
#include <string>

#include "integrate/dopri5.h"
#include "model4_loop.h"

namespace uamc::bench {

namespace {

struct Outcome {
  Y x;
  double evaluations_per_s;
  long steps = 0, rejected = 0;
};

Outcome rk4(Loop& L, double h, double T) {
  L.evaluations = 0;
  const long n = std::lround(T / h);
  const Y x = rk4_steps(L, L.initial(), 0.0, h, n);
  return {x, L.evaluations / T, n, 0};
}

Outcome dopri5(Loop& L, double rtol, double T) {
  L.evaluations = 0;
  Y x = L.initial(), k1 = L.f(0.0, x);
  Y mask = Y::Ones();
  mask.segment<3>(kQ).setZero();  // quadratures do not feed back: not error-controlled
  double t = 0, h = 1e-4;
  Dopri5StepControl control;
  Outcome o;
  while (t < T - 1e-12) {
    h = std::min(h, T - t);
    const auto r = dopri5_step(t, x, k1, h, [&](double s, const Y& y) { return L.f(s, y); });
    const double e = dopri5_error_norm<Y>(r.err, x, r.y1, rtol, 1e-6, mask);
    if (e <= 1.0) {
      t += h;
      x = r.y1;
      const Y before = x;
      L.project(x);
      const bool projected = x != before;
      k1 = projected ? L.f(t, x) : r.k7;  // first same as last, unless the projection moved â
      ++o.steps;
      h = control.next_after_accept(h, e);
    } else {
      ++o.rejected;
      h = Dopri5StepControl::next_after_reject(h, e);
    }
  }
  o.x = x;
  o.evaluations_per_s = L.evaluations / T;
  return o;
}

}  // namespace

void print_dopri5_prototype(double duration) {
  std::printf("\nPrototype, model (4) in closed loop (bench/dopri5_prototype.cpp): evaluations of the loop per\n"
              "simulated second, and the relative error of RMS position error, thrust and torque effort\n"
              "(quadratures integrated with the state) against RK4 at 0.0625 ms, %g s per run.\n\n", duration);
  std::printf("| scenario | method | evaluations per s | steps (rejected) | RMS error | thrust effort | torque effort |\n");
  std::printf("|---|---|---|---|---|---|---|\n");
  for (const char* name : {"fig4_figure8_fixed_arm", "fig6_pick_and_place"}) {
    Loop L = Loop::for_scenario(name);
    const Y ref = rk4(L, 0.0000625, duration).x;
    auto row = [&](const char* method, const Outcome& o) {
      std::printf("| %s | %s | %.0f | %ld (%ld) | %.4f %% | %.4f %% | %.4f %% |\n", name, method, o.evaluations_per_s,
                  o.steps, o.rejected, rms_error_percent(o.x, ref, duration),
                  relative_error_percent(o.x, ref, kQ + 1), relative_error_percent(o.x, ref, kQ + 2));
      std::fflush(stdout);
    };
    row("RK4 0.5 ms", rk4(L, 0.0005, duration));
    row("RK4 1 ms", rk4(L, 0.001, duration));
    for (double rtol : {1e-5, 1e-6, 1e-7}) {
      char label[64];
      std::snprintf(label, sizeof label, "Dormand-Prince 5(4), rtol %g", rtol);
      row(label, dopri5(L, rtol, duration));
    }
  }
}

}  // namespace uamc::bench
