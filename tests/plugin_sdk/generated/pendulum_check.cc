// The pendulum's generated dynamics (hybridgait_generate_dynamics) against its closed form,
// M = m l^2 + I and h = -m g l sin q, and against the generic evaluation of its kinematics.
#include <cmath>
#include <cstdio>

#include "pendulum.h"
#include "generated_pendulum.inc"

int main() {
  using MB = hybridgait::multibody::Multibody<sdk_test::Pendulum>;
  static_assert(MB::kGenerated, "the pendulum's dynamics are not generated");
  const MB mb;
  double worst = 0;
  for (const double q : {-2.0, -0.4, 0.0, 0.3, 1.7}) {
    const double dq = 0.7, p[1] = {1.3};
    MB::MatrixQ<double> M, Mg;
    MB::VectorQ<double> h, hg;
    mb.Dynamics(&q, &dq, p, &M, &h);
    mb.GenericDynamics(&q, &dq, p, &Mg, &hg);
    const double m_exact = 2.0 * 1.3 * 1.3 + 0.1, h_exact = -2.0 * 9.81 * 1.3 * std::sin(q);
    for (const double d : {M(0, 0) - m_exact, h[0] - h_exact, M(0, 0) - Mg(0, 0), h[0] - hg[0]}) {
      worst = std::fmax(worst, std::fabs(d));
    }
  }
  std::printf("generated pendulum: largest difference %.3g\n", worst);
  return worst < 1e-12 ? 0 : 1;
}
