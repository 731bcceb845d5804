#include "plant/flat_rk4.h"

#include <Eigen/Core>

#include "integrate/rk4.h"

namespace uamc {

namespace {

/// The flat state, then the stage's states (bounded size: no heap allocation in a step), with
/// the operations rk4_step takes (found by argument-dependent lookup).
struct FlatState {
  Eigen::Matrix<double, Eigen::Dynamic, 1, 0, Plant::kMaxFlatStates + StageController::kMaxStates, 1> v;
};

FlatState rk4_axpy(const FlatState& y, double a, const FlatState& k) { return {y.v + a * k.v}; }

FlatState rk4_combine(const FlatState& y, double c, const FlatState& k1, const FlatState& k2, const FlatState& k3,
                      const FlatState& k4) {
  return {y.v + c * (k1.v + 2.0 * k2.v + 2.0 * k3.v + k4.v)};
}

}  // namespace

void flat_rk4_step(Plant& plant, StageController* c, const PlantInput& in, double* x, double t, double h) {
  const int np = plant.flat_size(), nx = c ? c->num_states() : 0;
  FlatState y0;
  y0.v.resize(np + nx);
  plant.get_flat(y0.v.data());
  for (int j = 0; j < nx; ++j) y0.v(np + j) = x[j];
  const FlatState y1 = rk4_step(y0, h, [&](int stage, double offset, const FlatState& ys) {
    FlatState k;
    k.v.resize(np + nx);
    const double ts = t + offset;
    const PlantInput stage_in = c ? c->evaluate(stage, ts, plant.flat_view(ys.v.data(), ts), ys.v.data() + np, k.v.data() + np) : in;
    plant.flat_derivative(ys.v.data(), stage_in, k.v.data());
    return k;
  });
  plant.set_flat(y1.v.data(), t + h);
  for (int j = 0; j < nx; ++j) x[j] = y1.v(np + j);
}

}  // namespace uamc
