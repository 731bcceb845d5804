#include "plant/nominal_plant.h"


#include <Eigen/LU>

#include "common/math.h"
#include "plant/flat_rk4.h"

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

void NominalPlant::step(const PlantInput& in, double h) { flat_rk4_step(*this, nullptr, in, nullptr, t_, h); }

void NominalPlant::step_coupled(StageController& c, double* xc, double h) { flat_rk4_step(*this, &c, PlantInput{}, xc, t_, h); }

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

namespace {
// The flat layout of State (Plant::get_flat): p, v, R (column-major), ω.
namespace flat {
constexpr int kP = 0, kV = 3, kR = 6, kW = 15, kSize = 18;
}
static_assert(flat::kSize <= Plant::kMaxFlatStates, "model (4)'s state fits the flat vector");

NominalPlant::State from_flat(const double* y) {
  NominalPlant::State s;
  s.p = Eigen::Map<const Vec3>(y + flat::kP);
  s.v = Eigen::Map<const Vec3>(y + flat::kV);
  s.R = Eigen::Map<const Mat3>(y + flat::kR);
  s.w = Eigen::Map<const Vec3>(y + flat::kW);
  return s;
}

void to_flat(const NominalPlant::State& s, double* y) {
  Eigen::Map<Vec3>(y + flat::kP) = s.p;
  Eigen::Map<Vec3>(y + flat::kV) = s.v;
  Eigen::Map<Mat3>(y + flat::kR) = s.R;
  Eigen::Map<Vec3>(y + flat::kW) = s.w;
}
}  // namespace

int NominalPlant::flat_size() const { return flat::kSize; }

void NominalPlant::get_flat(double* y) const { to_flat(x_, y); }

void NominalPlant::set_flat(const double* y, double t) {
  x_ = from_flat(y);
  x_.R = orthonormalize(x_.R);  // as after an RK4 step
  t_ = t;
}

void NominalPlant::flat_joints(const double*, Vec2& alpha, Vec2& alpha_dot) const {  // no arm
  alpha.setZero();
  alpha_dot.setZero();
}

PlantState NominalPlant::flat_view(const double* y, double t) const {
  const State s = from_flat(y);
  PlantState ps;  // the stage state as RK4 passes it (R not re-orthonormalised)
  ps.t = t;
  ps.p_W = s.p;
  ps.v_W = s.v;
  ps.R_WB = s.R;
  ps.w_B = s.w;
  ps.alpha = alpha0_;
  return ps;
}

void NominalPlant::flat_derivative(const double* y, const PlantInput& in, double* dy) {
  to_flat(deriv(from_flat(y), in), dy);
}

}  // namespace uamc
