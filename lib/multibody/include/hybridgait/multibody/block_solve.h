// Solves with a mass matrix whose block of some coordinates is diagonal, for the constrained
// dynamics of Multibody<K> (multibody.h) when the mechanism declares such a block
// (K::kDiagonalMassBlock, mechanism.h).
//
// With the coordinates split into the diagonal block d (ND of them) and the rest a (NA = N - ND),
//   M = [[A, B], [B^T, D]],  D diagonal,
// M is positive definite exactly when D > 0 and the Schur complement S = A - B D^-1 B^T is, and
//   x = M^-1 r:  S x_a = r_a - B D^-1 r_d,   x_d = D^-1 (r_d - B^T x_a),
// so a factorization costs ND divisions and an NA x NA Cholesky instead of an N x N one. The
// entries of M inside the diagonal block off its diagonal are not read (the mechanism's
// declaration says they vanish; where generated code computes them they are round-off).
// The contact system G = J M^-1 J^T of one to four constraint rows is then solved by Cholesky
// (SolveSpd); a G that is only semidefinite (redundant constraints) is left to the caller.
// Double precision only; nothing allocates.
#pragma once

#include <array>
#include <cmath>

namespace hybridgait::multibody {

template <int N, int ND>
class DiagonalBlockSolver {
 public:
  static constexpr int kNa = N - ND;
  static_assert(ND >= 1 && kNa >= 1, "the diagonal block must be a proper subset");

  // `diagonal`: the ND coordinates of the diagonal block, increasing.
  explicit constexpr DiagonalBlockSolver(const std::array<int, ND>& diagonal) {
    int na = 0, nd = 0;
    for (int i = 0; i < N; ++i) {
      bool in_block = false;
      for (int k = 0; k < ND; ++k) in_block = in_block || diagonal[k] == i;
      if (in_block) {
        d_[nd++] = i;
      } else {
        a_[na++] = i;
      }
    }
  }

  // Factors M (column-major N x N; only the entries of A, B and the diagonal of D are read).
  // Returns false if M is not positive definite.
  bool Factor(const double* M) {
    for (int k = 0; k < ND; ++k) {
      const double dk = M[d_[k] * (N + 1)];
      if (!(dk > 0)) return false;
      dinv_[k] = 1 / dk;
      for (int i = 0; i < kNa; ++i) {
        b_[i][k] = M[a_[i] + N * d_[k]];
        bd_[i][k] = b_[i][k] * dinv_[k];
      }
    }
    for (int i = 0; i < kNa; ++i) {
      for (int j = 0; j <= i; ++j) {
        double s = M[a_[i] + N * a_[j]];
        for (int k = 0; k < ND; ++k) s -= bd_[i][k] * b_[j][k];
        for (int m = 0; m < j; ++m) s -= l_[i][m] * l_[j][m];
        if (i == j) {
          if (!(s > 0)) return false;
          l_[i][i] = std::sqrt(s);
          linv_[i] = 1 / l_[i][i];
        } else {
          l_[i][j] = s * linv_[j];
        }
      }
    }
    return true;
  }

  // x = M^-1 r (x may not alias r).
  void Solve(const double* r, double* x) const {
    double z[kNa];
    for (int i = 0; i < kNa; ++i) {
      double s = r[a_[i]];
      for (int k = 0; k < ND; ++k) s -= bd_[i][k] * r[d_[k]];
      for (int m = 0; m < i; ++m) s -= l_[i][m] * z[m];
      z[i] = s * linv_[i];
    }
    for (int i = kNa - 1; i >= 0; --i) {
      double s = z[i];
      for (int m = i + 1; m < kNa; ++m) s -= l_[m][i] * x[a_[m]];
      x[a_[i]] = s * linv_[i];
    }
    for (int k = 0; k < ND; ++k) {
      double s = r[d_[k]];
      for (int i = 0; i < kNa; ++i) s -= b_[i][k] * x[a_[i]];
      x[d_[k]] = dinv_[k] * s;
    }
  }

 private:
  int a_[kNa] = {}, d_[ND] = {};
  double dinv_[ND] = {};
  double b_[kNa][ND] = {}, bd_[kNa][ND] = {};  // B and B D^-1
  double l_[kNa][kNa] = {}, linv_[kNa] = {};   // Cholesky factor of S and its diagonal's inverse
};

// Solves G x = b for G symmetric positive definite (K x K, row-major, lower triangle read) by
// Cholesky. Returns false (x untouched) if a pivot is not positive: G is singular or indefinite.
template <int K>
bool SolveSpd(const double (&G)[K][K], const double (&b)[K], double (&x)[K]) {
  double L[K][K] = {}, inv[K], z[K];
  for (int i = 0; i < K; ++i) {
    for (int j = 0; j <= i; ++j) {
      double s = G[i][j];
      for (int m = 0; m < j; ++m) s -= L[i][m] * L[j][m];
      if (i == j) {
        if (!(s > 0)) return false;
        L[i][i] = std::sqrt(s);
        inv[i] = 1 / L[i][i];
      } else {
        L[i][j] = s * inv[j];
      }
    }
  }
  for (int i = 0; i < K; ++i) {
    double s = b[i];
    for (int m = 0; m < i; ++m) s -= L[i][m] * z[m];
    z[i] = s * inv[i];
  }
  for (int i = K - 1; i >= 0; --i) {
    double s = z[i];
    for (int m = i + 1; m < K; ++m) s -= L[m][i] * x[m];
    x[i] = s * inv[i];
  }
  return true;
}

}  // namespace hybridgait::multibody
