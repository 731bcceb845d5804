// The true parameters the scenario implies, as the controller sees them (for V4,ψ and the
// exact-ω̇_d oracle) and as the theorem's assumption a ∈ [a_min, a_max] reads them.
#pragma once

#include "control/controller.h"
#include "model/scenario.h"

namespace uamc {

/// The constants of model (4) that the scenario implies (plant/nominal_plant.h,
/// nominal_constants), as the controller's TrueParameters: used for V4,ψ in traces (on the
/// Bullet plant they are the lumped-mass approximation) and by the exact-ω̇_d oracle.
TrueParameters scenario_truth(const Scenario& sc, bool payload_attached);

/// True when the true a = 1/m of model (4) (with and, in pick-and-place, without the
/// payload) lies outside [controller.a_min, controller.a_max]: the adaptive law's theorem
/// then does not apply (the projection holds â at a bound). Recorded as the metric
/// `a_outside_bounds`.
bool a_outside_bounds(const Scenario& sc);

}  // namespace uamc
