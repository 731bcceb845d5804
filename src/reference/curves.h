// Curve references with exact derivatives up to snap: helix, circle, Lissajous, and the yaw
// modes shared by them (scenario `reference.helix`, `reference.lissajous`, `reference.yaw`).
//
// | kind      | p_d(t)                                                              |
// |-----------|---------------------------------------------------------------------|
// | helix     | centre + [r cos(w t + φ), r sin(w t + φ), c t],  w = 2π/period       |
// | circle    | the helix with c = 0                                                |
// | lissajous | centre_i + A_i sin(2π f_i t + φ_i), per axis                        |
// Yaw: constant ψ_d = value, or along the horizontal velocity ψ_d = atan2(v_y, v_x) + value,
// with ψ̇_d = (v_x a_y − v_y a_x)/D and ψ̈_d = (Ṅ D − N Ḋ)/D², N = v_x a_y − v_y a_x,
// D = v_x² + v_y², Ṅ = v_x j_y − v_y j_x, Ḋ = 2 (v_x a_x + v_y a_y) (held at its last
// value's formula with D floored at 1e-12 m²/s² where the vehicle has no horizontal velocity).
#pragma once

#include "model/scenario.h"
#include "reference/reference.h"

namespace uamc {

RefSample helix(const HelixParams& h, const CurveYawParams& yaw, double t, bool circle);
RefSample lissajous(const LissajousParams& l, const CurveYawParams& yaw, double t);

}  // namespace uamc
