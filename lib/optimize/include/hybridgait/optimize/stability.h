// A smooth upper bound on the largest Floquet multiplier modulus, for optimizing stability.
//
// The largest modulus (the spectral radius rho(M) of the monodromy matrix M) is not a smooth
// function of the parameters: where two real multipliers collide and leave the real axis as a
// complex pair, rho has a kink (for M = [[a, 1], [e, a]], rho = a + sqrt(e) for e > 0 and
// sqrt(a^2 - e) for e < 0), and where the largest two moduli cross, the maximum switches
// branches. A bound on each multiplier's modulus separately is no better: the moduli are not
// smooth at the same collisions. The measure used instead is Gelfand's
//   phi_k(M) = ||M^k||_F^(1/k),
// the Frobenius norm of the k-th power: a polynomial in M's entries under a root, so smooth
// wherever M^k != 0, whatever the eigenvalues do. It bounds from above,
//   rho(M) <= ||M^k||_2^(1/k) <= phi_k(M),
// so a constraint phi_k <= R guarantees every multiplier's modulus <= R, and it tends to rho as k
// grows: for a diagonalizable M = V D V^-1, phi_k <= (cond(V) sqrt(n))^(1/k) rho. k = 64 keeps
// the over-estimate below 2% on the gaits here (the quadruped's default gait, rho 1.922: phi_16
// 6.9% above, phi_32 3.9%, phi_64 1.6%; the actuated biped's, rho 0.737: 6.9%, 3.4%, 1.7%)
// while the function stays smooth enough for the optimizer (its curvature near collisions grows
// with k).
#pragma once

#include <Eigen/Core>

namespace hybridgait {

// The power k of the optimizer's stability measure (a power of two: k = 2^6).
inline constexpr int kStabilityPower = 64;

// phi_k(M) = ||M^k||_F^(1/k) for a square M and k a power of two >= 1, by repeated squaring with
// the scale kept apart as a logarithm (no overflow however large rho^k). 0 when M^k = 0; NaN if M
// is not finite. Throws InvalidArgument if M is not square or k is not a power of two.
double SpectralRadiusBound(const Eigen::Ref<const Eigen::MatrixXd>& m, int k = kStabilityPower);

}  // namespace hybridgait
