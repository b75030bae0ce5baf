// The optimizer's stability measure phi_k(M) = ||M^k||_F^(1/k) (hybridgait/optimize/stability.h)
// against closed forms: a diagonal matrix, the bound rho(M) <= phi_k(M) on non-normal matrices
// with their eigenvalues from Eigen, Gelfand's limit, and smoothness where two multipliers
// collide (where the spectral radius has a kink); no overflow at large scales; bad input.
#include "hybridgait/optimize/stability.h"

#include <algorithm>
#include <cmath>
#include <random>

#include <Eigen/Eigenvalues>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "hybridgait/core/errors.h"

namespace hybridgait {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

double SpectralRadius(const Eigen::MatrixXd& m) {
  const Eigen::EigenSolver<Eigen::MatrixXd> es(m, /*computeEigenvectors=*/false);
  double rho = 0;
  for (Eigen::Index i = 0; i < es.eigenvalues().size(); ++i) {
    rho = std::max(rho, std::hypot(es.eigenvalues()[i].real(), es.eigenvalues()[i].imag()));
  }
  return rho;
}

TEST(StabilityMeasure, DiagonalMatrixIsThePowerMeanOfItsEntries) {
  Eigen::MatrixXd d = Eigen::Vector3d(1.9, -0.5, 0.3).asDiagonal();
  const double expected =
      std::pow(std::pow(1.9, 32) + std::pow(0.5, 32) + std::pow(0.3, 32), 1.0 / 32);
  EXPECT_NEAR(SpectralRadiusBound(d, 16), expected, 1e-14 * expected);
  const double k2 = 2.0 * kStabilityPower;
  const double default_k = std::pow(
      std::pow(1.9, k2) + std::pow(0.5, k2) + std::pow(0.3, k2), 1 / k2);
  EXPECT_NEAR(SpectralRadiusBound(d), default_k, 1e-14 * default_k);
  EXPECT_NEAR(SpectralRadiusBound(d, 1), d.norm(), 1e-15);
  EXPECT_NEAR(SpectralRadiusBound(d, 2), std::pow((d * d).norm(), 0.5), 1e-15);
}

// rho <= phi_k for any matrix, and phi_k -> rho (Gelfand): within 1% at k = 1024 on random
// non-normal 6 x 6 matrices, each phi_k no larger than the one of half the power by more than
// rounding (||A^2k||_F <= ||A^k||_F^2).
TEST(StabilityMeasure, BoundsTheSpectralRadiusFromAboveAndTendsToIt) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::MatrixXd m(6, 6);
    for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = u(rng);
    const double rho = SpectralRadius(m);
    double previous = SpectralRadiusBound(m, 1);
    for (int k = 2; k <= 1024; k *= 2) {
      const double phi = SpectralRadiusBound(m, k);
      EXPECT_GE(phi, rho * (1 - 1e-12)) << "trial " << trial << ", k " << k;
      EXPECT_LE(phi, previous * (1 + 1e-12)) << "trial " << trial << ", k " << k;
      previous = phi;
    }
    EXPECT_LT(previous, 1.01 * rho) << "trial " << trial;
  }
}

// M(e) = [[a, 1], [e, a]]: two real multipliers a +- sqrt(e) for e > 0 collide at e = 0 and leave
// as the pair a +- i sqrt(-e). The spectral radius has a kink there (slope +infinity on one side,
// -1/(2a) on the other); phi_16 is a polynomial under a root, so its one-sided difference
// quotients agree with each other and with the closed-form derivative of
// ||M^16||_F^2 = sum of squares of the binomial sums.
TEST(StabilityMeasure, IsSmoothWhereMultipliersCollide) {
  const double a = 0.9;
  auto m = [a](double e) {
    Eigen::Matrix2d x;
    x << a, 1, e, a;
    return Eigen::MatrixXd(x);
  };
  const double h = 1e-6;
  const double f0 = SpectralRadiusBound(m(0), 16);
  const double forward = (SpectralRadiusBound(m(h), 16) - f0) / h;
  const double backward = (f0 - SpectralRadiusBound(m(-h), 16)) / h;
  // At e = 0, M^16 = a^16 I + 16 a^15 N (N = [[0, 1], [0, 0]]) and d M^16 / de is
  // sum_j M^j E M^(15-j) (E = [[0, 0], [1, 0]]); d ||M^16||_F^2 / de = 2 <M^16, dM^16/de>.
  Eigen::Matrix2d n, e, p16 = Eigen::Matrix2d::Zero(), d16 = Eigen::Matrix2d::Zero();
  n << 0, 1, 0, 0;
  e << 0, 0, 1, 0;
  auto power = [&](int j) {  // (aI + N)^j = a^j I + j a^(j-1) N
    return Eigen::Matrix2d(std::pow(a, j) * Eigen::Matrix2d::Identity() +
                           (j > 0 ? j * std::pow(a, j - 1) : 0.0) * n);
  };
  p16 = power(16);
  for (int j = 0; j < 16; ++j) d16 += power(j) * e * power(15 - j);
  const double norm2 = p16.squaredNorm();
  const double exact = std::pow(norm2, 1.0 / 32) / 32 * (2 * (p16.cwiseProduct(d16)).sum()) / norm2;
  EXPECT_NEAR(forward, exact, 1e-4 * std::abs(exact));
  EXPECT_NEAR(backward, exact, 1e-4 * std::abs(exact));
  // The spectral radius's one-sided slopes: near sqrt(h)/h on one side, -1/(2a) on the other.
  const double r0 = SpectralRadius(m(0));
  EXPECT_GT((SpectralRadius(m(h)) - r0) / h, 100);
  EXPECT_NEAR((r0 - SpectralRadius(m(-h))) / h, -1 / (2 * a), 1e-3);
}

TEST(StabilityMeasure, LargeAndNilpotentMatrices) {
  const Eigen::MatrixXd big = 1e30 * Eigen::MatrixXd::Identity(3, 3);
  EXPECT_NEAR(SpectralRadiusBound(big), 1e30 * std::pow(3.0, 0.5 / kStabilityPower), 1e-13 * 1e30);
  Eigen::MatrixXd nil = Eigen::MatrixXd::Zero(3, 3);
  nil(0, 1) = nil(1, 2) = 1;
  EXPECT_EQ(SpectralRadiusBound(nil), 0);
  EXPECT_EQ(SpectralRadiusBound(Eigen::MatrixXd::Zero(2, 2)), 0);
  Eigen::MatrixXd bad = Eigen::MatrixXd::Identity(2, 2);
  bad(1, 0) = std::nan("");
  EXPECT_TRUE(std::isnan(SpectralRadiusBound(bad)));
  EXPECT_THAT([] { SpectralRadiusBound(Eigen::MatrixXd::Zero(2, 3)); },
              ThrowsMessage<InvalidArgument>(HasSubstr("square")));
  EXPECT_THAT([] { SpectralRadiusBound(Eigen::MatrixXd::Zero(2, 2), 3); },
              ThrowsMessage<InvalidArgument>(HasSubstr("power of two")));
}

}  // namespace
}  // namespace hybridgait
