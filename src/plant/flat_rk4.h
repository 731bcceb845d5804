// The plants' fixed-step RK4 (physics.integrator: rk4): one classical RK4 step
// (integrate/rk4.h) of a plant's flat state (Plant::get_flat, flat_view, flat_derivative,
// set_flat) together with the states of a StageController, the controller evaluated at
// every stage. The one RK4 of both plants, for step() (inputs held: no stage controller) and
// step_coupled(); what stays in a plant is what cannot be a stepper over its flat state
// (the Bullet plant's semi-implicit Euler: Bullet's own velocity and position update).
#pragma once

#include "plant/plant.h"

namespace uamc {

/// Advances `plant` from time t over h; `c` (may be null: the inputs `in` held, no states)
/// gives the inputs at each stage and the derivative of its c->num_states() states x. Ends
/// with plant.set_flat(y, t + h), which normalises the rotation.
void flat_rk4_step(Plant& plant, StageController* c, const PlantInput& in, double* x, double t, double h);

}  // namespace uamc
