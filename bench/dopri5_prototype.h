// Prototype of the error-controlled integrator (integrate/dopri5.h) on the paper's model
// (4) in closed loop with the adaptive law: f-evaluations per simulated second and metric
// errors of Dormand–Prince 5(4) at several tolerances against classical RK4, all against an
// RK4 dt/8 reference. Not the trial loop: evaluations, not Bullet time, are compared.
#pragma once

namespace uamc::bench {

/// Prints the comparison for the three paper scenarios' references and gains (on model (4)
/// the arm is rigid, so Fig. 4 and Fig. 5 coincide and only Fig. 4 and Fig. 6 are run).
void print_dopri5_prototype(double duration);

}  // namespace uamc::bench
