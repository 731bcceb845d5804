// What bounds the explicit step on the Bullet closed loop (Fig. 4): the eigenvalues of
// the finite-difference Jacobian of the loop that physics.integrator dopri5 integrates, the
// plant's flat state (Plant::flat_derivative, Bullet's ABA) followed by the loop's states
// (sim/coupled_loop.h: x_c, the joint-loop integrals, the motor speeds), at given times.
//   uamc_loop_eigenvalues SCENARIO T1 [T2 ...]
// SCENARIO names campaigns/scenarios/SCENARIO.yaml; the state is reached by RK4 at 0.0625 ms.
// For each time it prints the modes with |λ| >= 50 1/s, each with the share of its eigenvector
// in the joint states (α, α̇, ∫e), and the eigenvalues of the joint servo alone: the 4x4 system
// α̈ = G (∂τ/∂α α + ∂τ/∂α̇ α̇) with G = ∂α̈/∂τ (Plant::flat_joint_torque_response).
#include <Eigen/Eigenvalues>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "config/scenario_yaml.h"
#include "plant/plant.h"
#include "plant/wind.h"
#include "sim/coupled_loop.h"
#include "sim/plant_side.h"
#include "sim/trial.h"

using namespace uamc;

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s SCENARIO T1 [T2 ...]  (times in s, increasing)\n", argv[0]);
    return 2;
  }
  Scenario sc = load_scenario_file(std::string(UAMC_SOURCE_DIR) + "/campaigns/scenarios/" + argv[1] + ".yaml");
  const double h = 0.0000625;
  sc.physics.integrator = Integrator::kRk4;
  sc.physics.dt = sc.controller.dt = h;
  std::unique_ptr<Plant> plant = make_plant(sc.physics.plant);
  const ArmRefSample arm0 = evaluate_arm_reference(sc.arm_motion, sc.reference, 0.0);
  plant->reset(sc, sc.initial.alpha_from_reference ? arm0.alpha : sc.initial.alpha,
               sc.initial.alpha_from_reference ? arm0.alpha_dot : sc.initial.alpha_dot);
  const bool attached = payload_attached(sc.reference, 0.0);
  plant->set_payload_attached(attached);
  const std::unique_ptr<Controller> ctrl = make_controller(sc.controller);
  ctrl->set_truth(scenario_truth(sc, attached));
  WindField wind;
  wind.reset(sc.wind, sc.run.duration, sc.noise_key);
  const PlantSide side(sc, wind);
  CoupledLoop loop(sc, *ctrl, side);
  loop.base_input.force_ext_W = sc.disturbance.force_W;
  loop.base_input.torque_ext_B = sc.disturbance.torque_B;
  const int np = plant->flat_size(), nl = loop.num_states(), n = np + nl;
  double xc[StageController::kMaxStates] = {};
  {
    const PlantState s0 = plant->state();
    ctrl->initial_state({0.0, s0.p_W, s0.v_W, s0.R_WB, s0.w_B}, evaluate_reference(sc.reference, 0.0), xc);
    if (side.num_states() > 0) {
      loop.prepare(0.0, s0, xc, nullptr);
      side.initial_states(loop.out0.cmd, xc + loop.motor_offset());
    }
  }
  const auto f = [&](double t, const Eigen::VectorXd& y) {
    Eigen::VectorXd dy(n);
    const PlantState s = plant->flat_view(y.data(), t);
    const PlantInput in = loop.evaluate(1, t, s, y.data() + np, dy.data() + np);
    plant->flat_derivative(y.data(), in, dy.data());
    return dy;
  };
  long step = 0;
  for (int a = 2; a < argc; ++a) {
    const long target = std::lround(std::atof(argv[a]) / h);
    for (; step < target; ++step) {
      plant->step_coupled(loop, xc, h);
      ctrl->project(xc);
    }
    const double t = step * h;
    Eigen::VectorXd y(n);
    plant->get_flat(y.data());
    std::copy(xc, xc + nl, y.data() + np);
    Eigen::MatrixXd J(n, n);
    for (int j = 0; j < n; ++j) {
      const double e = 1e-6 * std::max(1.0, std::abs(y(j)));
      Eigen::VectorXd p = y, m = y;
      p(j) += e;
      m(j) -= e;
      J.col(j) = (f(t, p) - f(t, m)) / (2 * e);
    }
    plant->set_flat(y.data(), t);  // the multibody back at y
    const PlantState s = plant->flat_view(y.data(), t);
    std::printf("%s t=%g s: alpha = (%.4g, %.4g) rad, alpha_dot = (%.3g, %.3g) rad/s\n", argv[1], t, s.alpha(0),
                s.alpha(1), s.alpha_dot(0), s.alpha_dot(1));
    // Which components are the joint states (α, α̇ of the flat layout, then ∫e).
    Eigen::VectorXd joint_mask = Eigen::VectorXd::Zero(n);
    for (int j = 0; j < np; ++j) {
      Eigen::VectorXd ej = Eigen::VectorXd::Zero(np);
      ej(j) = 1;
      Vec2 al, ald;
      plant->flat_joints(ej.data(), al, ald);
      if (al.norm() + ald.norm() > 0) joint_mask(j) = 1;
    }
    joint_mask(np + loop.joint_integral_offset()) = joint_mask(np + loop.joint_integral_offset() + 1) = 1;
    Eigen::EigenSolver<Eigen::MatrixXd> es(J);
    std::printf("  closed loop, |l| >= 50 1/s: eigenvalue [share of the eigenvector in alpha, alpha_dot, int e]\n");
    for (int i = 0; i < n; ++i) {
      const std::complex<double> l = es.eigenvalues()(i);
      if (std::abs(l) < 50) continue;
      const Eigen::VectorXcd v = es.eigenvectors().col(i);
      const double share = (v.array() * joint_mask.array()).matrix().squaredNorm() / v.squaredNorm();
      std::printf("    %.1f %+.1fi  [%.3f]\n", l.real(), l.imag(), share);
    }
    // The joint servo alone.
    double d_dtau[2 * Plant::kMaxFlatStates];
    plant->flat_joint_torque_response(y.data(), d_dtau);
    Eigen::Matrix2d G;
    for (int j = 0; j < 2; ++j) {
      Vec2 al, ald;
      plant->flat_joints(d_dtau + j * np, al, ald);
      G.col(j) = ald;
    }
    const JointPidGradient g = loop.joint_gradient(t, s, y.data() + np);
    Eigen::Matrix4d S = Eigen::Matrix4d::Zero();
    S.block<2, 2>(0, 2).setIdentity();
    S.block<2, 2>(2, 0) = G * g.d_alpha.asDiagonal();
    S.block<2, 2>(2, 2) = G * g.d_alpha_dot.asDiagonal();
    std::printf("  G = d(alpha_ddot)/d(tau_j) = [%.1f %.1f; %.1f %.1f] 1/(kg m^2)\n", G(0, 0), G(0, 1), G(1, 0), G(1, 1));
    const Eigen::Vector4cd ls = Eigen::EigenSolver<Eigen::Matrix4d>(S).eigenvalues();
    std::printf("  joint servo alone (alpha, alpha_dot):");
    for (int i = 0; i < 4; ++i) std::printf(" (%.1f %+.1fi)", ls(i).real(), ls(i).imag());
    std::printf("\n");
    plant->set_flat(y.data(), t);
  }
}
