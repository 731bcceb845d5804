// External loads on the UAV: the disturbances of the scenario (constant, step, sinusoid) and
// the rotor drag in wind (Faessler, Franchi and Scaramuzza, "Differential flatness of
// quadrotor dynamics subject to rotor drag", IEEE RA-L 3(2), 2018, eq. (2)):
//     f_drag_W = −R_WB D R_WBᵀ (v_W − v_wind_W),  D = diag(d_x, d_y, d_z)  (kg/s),
// applied at the UAV CoM. The wind comes from plant/wind.h.
#pragma once

#include "common/types.h"
#include "model/scenario.h"
#include "plant/plant.h"
#include "plant/wind.h"

namespace uamc {

/// The rotor drag force in W for the attitude R_WB, the drag diagonal D (frame B) and the
/// air-relative velocity v_air_W = v_W − v_wind_W.
Vec3 rotor_drag_W(const Mat3& R_WB, const Vec3& drag_B, const Vec3& v_air_W);

/// Time-varying external loads. With every time-varying part zero, `active()` is false and
/// the caller keeps the constant disturbance exactly as before.
class ExternalLoads {
 public:
  ExternalLoads(const Scenario& sc, const WindField& wind);
  bool active() const { return active_; }
  /// Sets in.force_ext_W and in.torque_ext_B for the plant state s at time t.
  void apply(double t, const PlantState& s, PlantInput& in) const;

 private:
  const DisturbanceParams& d_;
  const AeroParams& aero_;
  const WindField& wind_;
  bool step_, sine_, drag_, active_;
};

}  // namespace uamc
