// Where the closed loop is stiff: eigenvalues of the finite-difference Jacobian of model (4)
// in closed loop with the adaptive law (bench/model4_loop.h) at given times of a scenario.
//   uamc_stiffness_eigenvalues SCENARIO T1 [T2 ...]
// SCENARIO names campaigns/scenarios/SCENARIO.yaml; the state is reached by RK4 at 0.1 ms.
#include <Eigen/Eigenvalues>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "model4_loop.h"

using namespace uamc;
using namespace uamc::bench;

namespace {

using Jacobian = Eigen::Matrix<double, kN, kN>;

// Central differences, step relative to each component's size.
Jacobian jacobian(Loop& L, double t, const Y& x) {
  Jacobian J;
  for (int j = 0; j < kN; ++j) {
    const double e = 1e-6 * std::max(1.0, std::abs(x(j)));
    Y a = x, b = x;
    a(j) += e;
    b(j) -= e;
    J.col(j) = (L.f(t, a) - L.f(t, b)) / (2 * e);
  }
  return J;
}

void print_eigenvalues(const char* what, const Eigen::MatrixXd& M, double min_modulus) {
  std::printf("  %s:", what);
  const Eigen::VectorXcd l = Eigen::EigenSolver<Eigen::MatrixXd>(M).eigenvalues();
  for (int i = 0; i < l.size(); ++i)
    if (std::abs(l(i)) >= min_modulus) std::printf(" (%.1f %+.1fi)", l(i).real(), l(i).imag());
  std::printf("\n");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s SCENARIO T1 [T2 ...]  (times in s, increasing)\n", argv[0]);
    return 2;
  }
  Loop L = Loop::for_scenario(argv[1]);
  constexpr double h = 1e-4;
  Y x = L.initial();
  long step = 0;
  for (int a = 2; a < argc; ++a) {
    const long n = std::lround(std::atof(argv[a]) / h);
    x = rk4_steps(L, x, step * h, h, n - step);
    step = n;
    const double t = step * h;
    const Jacobian J = jacobian(L, t, x);
    const AbcState cs = AbcState::unpack(x.data() + kC);
    std::printf("%s t=%g s: u=%.4g a_hat=%.4g |p - p_d|=%.4g m\n", argv[1], t, cs.u(), cs.a_hat,
                (x.segment<3>(kP) - evaluate_reference(L.sc.reference, t).p).norm());
    print_eigenvalues("closed loop, |l| >= 5 1/s", J, 5.0);
    print_eigenvalues("(a_u, a_hat) block", J.block<2, 2>(kC, kC), 0.0);
  }
}
