#include "sim/truth.h"

#include "common/math.h"
#include "plant/nominal_plant.h"
#include "reference/reference.h"

namespace uamc {

TrueParameters scenario_truth(const Scenario& sc, bool attached) {
  const TrueModelConstants c = nominal_constants(sc, attached);
  return {c.a, inertia_to_Jv(c.J), c.d_f, c.d_tau};
}

bool a_outside_bounds(const Scenario& sc) {
  const ControllerParams& k = sc.controller;
  for (bool attached : {false, true}) {
    if (attached && sc.reference.kind != kind_id<PickPlace>) continue;
    const double a = nominal_constants(sc, attached).a;
    if (a < k.a_min || a > k.a_max) return true;
  }
  return false;
}

}  // namespace uamc
