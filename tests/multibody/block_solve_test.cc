// The block solve of the constrained dynamics (multibody/block_solve.h): DiagonalBlockSolver and
// SolveSpd against Eigen's dense factorizations on random matrices, and the quadruped's
// declaration of a diagonal leg block (bounding_quadruped::Mechanism::kDiagonalMassBlock) against
// its mass matrix from the generic kinematics, with its block-solved constrained dynamics against
// the dense solve in every contact phase.
#include <array>
#include <cmath>
#include <random>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/LU>
#include <gtest/gtest.h>

#include "bounding_quadruped/bounding_quadruped.h"
#include "hybridgait/multibody/block_solve.h"

namespace hybridgait {
namespace {

using multibody::ContactSet;
using multibody::DiagonalBlockSolver;

// A random positive definite 7 x 7 matrix whose block of `diagonal` is diagonal: the Gram matrix
// of random rows, with the block's off-diagonal entries removed and the diagonal raised enough.
Eigen::Matrix<double, 7, 7> BlockMatrix(std::mt19937& rng, const std::array<int, 4>& diagonal) {
  std::uniform_real_distribution<double> u(-1, 1);
  Eigen::Matrix<double, 7, 7> R;
  for (int i = 0; i < 7; ++i) {
    for (int j = 0; j < 7; ++j) R(i, j) = u(rng);
  }
  Eigen::Matrix<double, 7, 7> M = R.transpose() * R;
  for (int a : diagonal) {
    for (int b : diagonal) {
      if (a != b) M(a, b) = 0;
    }
    M(a, a) += 7;
  }
  return M;
}

TEST(BlockSolve, SchurComplementSolveMatchesCholeskyOfTheWholeMatrix) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  const std::array<int, 4> diagonal = {1, 3, 4, 6};
  for (int draw = 0; draw < 50; ++draw) {
    const Eigen::Matrix<double, 7, 7> M = BlockMatrix(rng, diagonal);
    Eigen::Matrix<double, 7, 1> r;
    for (int i = 0; i < 7; ++i) r[i] = u(rng);
    DiagonalBlockSolver<7, 4> solver(diagonal);
    ASSERT_TRUE(solver.Factor(M.data()));
    Eigen::Matrix<double, 7, 1> x;
    solver.Solve(r.data(), x.data());
    const Eigen::Matrix<double, 7, 1> ref = M.llt().solve(r);
    // Both backward stable: the difference is bounded by cond(M) eps |x|.
    const double cond = M.norm() * M.inverse().norm();
    EXPECT_LE((x - ref).norm(), 10 * cond * 1e-16 * ref.norm()) << "draw " << draw;
    EXPECT_LE((M * x - r).norm(), 1e-13 * (M.norm() * x.norm() + r.norm())) << "draw " << draw;
  }
}

TEST(BlockSolve, NotPositiveDefiniteIsRefused) {
  std::mt19937 rng(11);
  const std::array<int, 4> diagonal = {0, 2, 4, 5};
  Eigen::Matrix<double, 7, 7> M = BlockMatrix(rng, diagonal);
  DiagonalBlockSolver<7, 4> solver(diagonal);
  M(4, 4) = -1;  // a non-positive diagonal entry of the block
  EXPECT_FALSE(solver.Factor(M.data()));
  M = BlockMatrix(rng, diagonal);
  M(3, 3) = -50;  // an indefinite Schur complement
  EXPECT_FALSE(solver.Factor(M.data()));
  M(3, 3) = std::nan("");
  EXPECT_FALSE(solver.Factor(M.data()));
}

TEST(BlockSolve, SmallSpdSolveMatchesEigenAndRefusesSemidefinite) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int draw = 0; draw < 20; ++draw) {
    Eigen::Matrix4d R;
    for (int i = 0; i < 4; ++i) {
      for (int j = 0; j < 4; ++j) R(i, j) = u(rng);
    }
    const Eigen::Matrix4d G = R.transpose() * R + 0.1 * Eigen::Matrix4d::Identity();
    double g[4][4], b[4], x[4];
    for (int i = 0; i < 4; ++i) {
      b[i] = u(rng);
      for (int j = 0; j < 4; ++j) g[i][j] = G(i, j);
    }
    ASSERT_TRUE(multibody::SolveSpd<4>(g, b, x));
    const Eigen::Vector4d ref = G.llt().solve(Eigen::Map<const Eigen::Vector4d>(b));
    const double cond = G.norm() * G.inverse().norm();
    for (int i = 0; i < 4; ++i) EXPECT_NEAR(x[i], ref[i], 10 * cond * 1e-16 * ref.norm());
  }
  // Two equal constraint rows: G = [[1, 1], [1, 1]] is semidefinite.
  const double g[2][2] = {{1, 1}, {1, 1}}, b[2] = {1, 1};
  double x[2] = {0, 0};
  EXPECT_FALSE(multibody::SolveSpd<2>(g, b, x));
}

class QuadrupedBlock : public ::testing::Test {
 protected:
  using Body = multibody::Multibody<bounding_quadruped::Mechanism>;
  Body body_;
  BoundingQuadruped model_;
  Eigen::VectorXd p_ = model_.DefaultParameters();
  std::mt19937 rng_{5};
  // A random state around the default one, with motor inputs at a random clock value.
  void Draw(double* q, double* dq, double* u) {
    std::uniform_real_distribution<double> d(-0.3, 0.3);
    const Eigen::VectorXd y = model_.DefaultContinuousState();
    for (int i = 0; i < 7; ++i) {
      q[i] = y[bounding_quadruped::kQ[static_cast<size_t>(i)]] + d(rng_);
      dq[i] = y[bounding_quadruped::kDQ[static_cast<size_t>(i)]] + 3 * d(rng_);
    }
    model_.MotorStates(1 + d(rng_), p_.data(), u);
  }
};

TEST_F(QuadrupedBlock, DeclaredLegBlockOfTheMassMatrixIsDiagonal) {
  static_assert(Body::kBlockSolve, "the quadruped declares its diagonal leg block");
  for (int draw = 0; draw < 20; ++draw) {
    double q[7], dq[7], u[8];
    Draw(q, dq, u);
    Body::MatrixQ<double> M;
    Body::VectorQ<double> h;
    body_.GenericDynamics(q, dq, p_.data(), &M, &h);
    for (int a : bounding_quadruped::Mechanism::kDiagonalMassBlock) {
      EXPECT_GT(M(a, a), 1e-3);
      for (int b : bounding_quadruped::Mechanism::kDiagonalMassBlock) {
        if (a != b) {
          EXPECT_LE(std::abs(M(a, b)), 1e-16 * M.norm()) << a << "," << b;
        }
      }
    }
  }
}

TEST_F(QuadrupedBlock, BlockSolvedConstrainedDynamicsMatchTheDenseSolveInEveryPhase) {
  for (int draw = 0; draw < 20; ++draw) {
    double q[7], dq[7], u[8];
    Draw(q, dq, u);
    for (unsigned bits = 0; bits < 4; ++bits) {
      const ContactSet set = ContactSet::FromBits(bits);
      Body::VectorQ<double> a, b;
      Body::ContactVectors<double> la, lb;
      const auto sa = body_.SolveConstrainedDynamics(q, dq, p_.data(), set, &a, &la, u);
      const auto sb = body_.DenseConstrainedDynamics(q, dq, p_.data(), set, &b, &lb, u);
      ASSERT_EQ(sa, sb) << "draw " << draw << " set " << bits;
      ASSERT_EQ(sa, multibody::SolveStatus::kOk);
      for (int i = 0; i < 7; ++i) {
        EXPECT_NEAR(a[i], b[i], 1e-12 * (1 + b.norm())) << "draw " << draw << " set " << bits;
      }
      for (int c = 0; c < 2; ++c) {
        for (int r = 0; r < 2; ++r) {
          EXPECT_NEAR(la[c][r], lb[c][r], 1e-12 * (1 + lb[c].norm()))
              << "draw " << draw << " set " << bits;
        }
      }
    }
  }
}

}  // namespace
}  // namespace hybridgait
