#include "plant/nominal_plant.h"

#include <array>

#include <Eigen/LU>

#include "common/math.h"

namespace uamc {

TrueModelConstants nominal_constants(const Scenario& s, bool payload_attached) {
  const NominalModelParams& nom = s.physics.nominal;
  double m = nom.lump_arm_mass ? total_mass(s.vehicle) : s.vehicle.mass;
  if (payload_attached) m += s.payload.mass;
  TrueModelConstants c;
  c.a = 1.0 / m;
  c.J = nom.use_vehicle_inertia ? s.vehicle.inertia_B : nom.inertia_B;
  c.d_f = s.disturbance.force_W * c.a;
  c.d_tau = s.disturbance.torque_B;
  return c;
}

NominalPlant::NominalPlant() { reset(Scenario{}, Vec2::Zero(), Vec2::Zero()); }

void NominalPlant::reset(const Scenario& s, const Vec2& alpha0, const Vec2& /*alpha_dot0*/) {
  attached_ = false;
  constants_ = nominal_constants(s, false);
  a_detached_ = constants_.a;
  payload_mass_ = s.payload.mass;
  force_W_ = s.disturbance.force_W;
  J_inv_ = constants_.J.inverse();
  t_ = 0.0;
  alpha0_ = alpha0;
  const InitialState& init = s.initial;
  x_.p = init.p_W;
  x_.v = init.v_W;
  x_.R = rotation_from_euler_zyx(init.rpy(0), init.rpy(1), init.rpy(2));
  x_.w = init.w_B;
}

NominalPlant::State NominalPlant::deriv(const State& s, const PlantInput& in) const {
  const double a = constants_.a;
  const Vec3 d_f = in.force_ext_W * a;
  const Vec3 d_tau = in.torque_ext_B;
  const Mat3& J = constants_.J;
  State k;
  k.p = s.v;                                                          // ṗ = v
  k.v = Vec3(0.0, 0.0, g_) - a * in.u * (s.R * Vec3::UnitZ()) + d_f;  // v̇ = g e3 − a u R e3 + d_f
  k.R = s.R * skew(s.w);                                              // Ṙ = R S(ω)
  k.w = J_inv_ * (-s.w.cross(J * s.w) + in.tau_B + d_tau);            // J ω̇ = −ω×Jω + τ + d_τ
  return k;
}

void NominalPlant::step(const PlantInput& in, double h) {
  rk4([&](int, double, const State&, const double*, double*) { return in; }, nullptr, 0, h);
}

void NominalPlant::step_coupled(StageController& c, double* xc, double h) {
  rk4(
      [&](int i, double off, const State& s, const double* x, double* kx) {
        PlantState ps;
        ps.t = t_ + off;
        ps.p_W = s.p;
        ps.v_W = s.v;
        ps.R_WB = s.R;
        ps.w_B = s.w;
        ps.alpha = alpha0_;
        return c.evaluate(i, t_ + off, ps, x, kx);
      },
      xc, c.num_states(), h);
}

// Classical RK4 of model (4) together with n extra (controller) states xc; `input` gives the
// stage inputs and the extra states' derivative: input(stage, time offset, stage state,
// xc at the stage, xc_dot).
template <class InputFn>
void NominalPlant::rk4(InputFn&& input, double* xc, int n, double h) {
  using Xc = std::array<double, StageController::kMaxStates>;
  auto add = [](const State& y, double a, const State& k) {
    State r;
    r.p = y.p + a * k.p;
    r.v = y.v + a * k.v;
    r.R = y.R + a * k.R;
    r.w = y.w + a * k.w;
    return r;
  };
  const State x0 = x_;
  Xc c0{}, cs{}, k1x{}, k2x{}, k3x{}, k4x{};
  if (n > 0) std::copy(xc, xc + n, c0.begin());
  auto stage = [&](int i, const State& s, double off, const Xc& x, Xc& kx) {
    return deriv(s, input(i, off, s, x.data(), kx.data()));
  };
  auto xadd = [&](const Xc& k, double a) {
    for (int j = 0; j < n; ++j) cs[j] = c0[j] + a * k[j];
    return cs;
  };
  const State k1 = stage(0, x0, 0.0, c0, k1x);
  const State k2 = stage(1, add(x0, 0.5 * h, k1), 0.5 * h, xadd(k1x, 0.5 * h), k2x);
  const State k3 = stage(2, add(x0, 0.5 * h, k2), 0.5 * h, xadd(k2x, 0.5 * h), k3x);
  const State k4 = stage(3, add(x0, h, k3), h, xadd(k3x, h), k4x);
  const double cc = h / 6.0;
  x_.p = x0.p + cc * (k1.p + 2.0 * k2.p + 2.0 * k3.p + k4.p);
  x_.v = x0.v + cc * (k1.v + 2.0 * k2.v + 2.0 * k3.v + k4.v);
  x_.R = orthonormalize(x0.R + cc * (k1.R + 2.0 * k2.R + 2.0 * k3.R + k4.R));
  x_.w = x0.w + cc * (k1.w + 2.0 * k2.w + 2.0 * k3.w + k4.w);
  for (int j = 0; j < n; ++j) xc[j] = c0[j] + cc * (k1x[j] + 2.0 * k2x[j] + 2.0 * k3x[j] + k4x[j]);
  t_ += h;
}

PlantState NominalPlant::state() const {
  PlantState s;
  s.t = t_;
  s.p_W = x_.p;
  s.v_W = x_.v;
  s.R_WB = x_.R;
  s.w_B = x_.w;
  s.alpha = alpha0_;
  s.alpha_dot = Vec2::Zero();
  return s;
}

void NominalPlant::set_payload_attached(bool attached) {
  // Only a changes: model (4) has one inertia J (the payload's own inertia is not in it), and
  // d_f = f_ext a is recomputed from the input each step.
  attached_ = attached;
  constants_.a = attached ? 1.0 / (1.0 / a_detached_ + payload_mass_) : a_detached_;
  constants_.d_f = force_W_ * constants_.a;
}

PlantInvariants NominalPlant::invariants() const {
  PlantInvariants inv;
  const double m = 1.0 / constants_.a;
  inv.total_mass = m;
  inv.com_W = x_.p;
  inv.linear_momentum_W = m * x_.v;
  inv.angular_momentum_W = x_.p.cross(m * x_.v) + x_.R * (constants_.J * x_.w);
  inv.kinetic_energy = 0.5 * m * x_.v.squaredNorm() + 0.5 * x_.w.dot(constants_.J * x_.w);
  inv.potential_energy = -m * g_ * x_.p.z();
  return inv;
}

void NominalPlant::set_gravity(double g) { g_ = g; }

}  // namespace uamc
