// Accuracy properties of the Dormand–Prince 5(4) pair (integrate/dopri5.h): the order of the
// step, of its error estimate and of its dense output, and tolerance-proportional global error
// of an error-controlled solve.
#include <catch2/catch.hpp>
#include <cmath>

#include "integrate/dopri5.h"

using namespace uamc;

namespace {

using Y2 = Eigen::Vector2d;

// The harmonic oscillator y'' = −y as a first-order system: exact solution (cos t, −sin t).
Y2 osc(double, const Y2& y) { return Y2(y(1), -y(0)); }
Y2 exact(double t) { return Y2(std::cos(t), -std::sin(t)); }

// Global error at t = 2 of fixed steps of size h.
double fixed_step_error(double h) {
  const int n = static_cast<int>(std::lround(2.0 / h));
  Y2 y = exact(0);
  double t = 0;
  for (int i = 0; i < n; ++i, t = i * h) y = dopri5_step(t, y, osc(t, y), h, osc).y1;
  return (y - exact(2.0)).norm();
}

}  // namespace

TEST_CASE("dopri5 is fifth order: halving the step divides the global error by about 32", "[integrate][dopri5]") {
  const double e1 = fixed_step_error(0.1), e2 = fixed_step_error(0.05);
  INFO("errors " << e1 << " " << e2);
  REQUIRE(e1 / e2 > 26.0);
  REQUIRE(e1 / e2 < 40.0);
}

TEST_CASE("dopri5's error estimate is the local error of an order-4 solution (ratio 32 per halving)",
          "[integrate][dopri5]") {
  const Y2 y0 = exact(0);
  const double a = dopri5_step(0.0, y0, osc(0, y0), 0.2, osc).err.norm();
  const double b = dopri5_step(0.0, y0, osc(0, y0), 0.1, osc).err.norm();
  INFO("estimates " << a << " " << b);
  REQUIRE(a > 0);
  REQUIRE(a / b > 26.0);
  REQUIRE(a / b < 40.0);
}

TEST_CASE("dopri5's dense output is fourth order inside the step and exact at its ends", "[integrate][dopri5]") {
  auto worst = [](double h) {
    const Y2 y0 = exact(0);
    const auto r = dopri5_step(0.0, y0, osc(0, y0), h, osc);
    REQUIRE((dopri5_dense(r, 0.0) - y0).norm() == 0.0);
    REQUIRE((dopri5_dense(r, 1.0) - r.y1).norm() < 1e-15);
    double e = 0;
    for (int i = 1; i < 10; ++i) e = std::max(e, (dopri5_dense(r, i / 10.0) - exact(i * h / 10.0)).norm());
    return e;
  };
  const double a = worst(0.4), b = worst(0.2);
  INFO("interpolation errors " << a << " " << b);
  // Local interpolation error O(h^5): a ratio of about 32 per halving (at least 16, order 4).
  REQUIRE(a / b > 16.0);
}

TEST_CASE("an error-controlled dopri5 solve meets its tolerance over many periods", "[integrate][dopri5]") {
  for (double rtol : {1e-6, 1e-9}) {
    Y2 y = exact(0), k1 = osc(0, y);
    double t = 0, h = 1e-3;
    const double T = 20 * 2 * 3.14159265358979323846;
    Dopri5StepControl control;
    int accepted = 0;
    while (t < T) {
      h = std::min(h, T - t);
      const auto r = dopri5_step(t, y, k1, h, osc);
      const double e = dopri5_error_norm<Y2>(r.err, y, r.y1, rtol, rtol, Y2::Ones());
      if (e <= 1.0) {
        t += h;
        y = r.y1;
        k1 = r.k7;
        ++accepted;
        h = control.next_after_accept(h, e);
      } else {
        h = Dopri5StepControl::next_after_reject(h, e);
      }
    }
    const double err = (y - exact(T)).norm();
    INFO("rtol " << rtol << " steps " << accepted << " global error " << err);
    // Local errors of about rtol per step accumulate over 20 periods: within 1000 rtol.
    REQUIRE(err < 1000 * rtol);
    REQUIRE(err > 0);
  }
}
