// Internal to the continuation layer: LimitCycleProblem's multiple-shooting equations.
//
// The unknowns X = [x_0; ...; x_{N-1}] are the segments' starts (each the n free states); segment
// k is one application of a map of strides / N strides from x_k (completed on the section at the
// point's parameters) in the discrete state segment k-1 ended in (segment 0: the problem's). The
// residual is
//
//   rows k n ..  (k = 0..N-2):  end_k[free] - x_{k+1}            (junction k)
//   rows (N-1) n ..:            end_{N-1}[periodic] - y_0[periodic]  (closing),
//
// and the Jacobian [dF/dX, dF/dlambda] is assembled from each segment's own StrideJacobian (exact
// sensitivities or central differences of that segment alone): A_k = d end_k[free] / d x_k on
// the block diagonal, -I beside it, the closing corner at column block 0, so a Jacobian costs N
// segment Jacobians instead of differences of the whole chain in every column.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "hybridgait/continuation/problem.h"
#include "hybridgait/core/model.h"
#include "hybridgait/poincare/stride_jacobian.h"
#include "hybridgait/poincare/stride_map.h"

namespace hybridgait {

class ShootingSegments {
 public:
  // `segment_map` has strides / segments strides and the problem's free and periodic states
  // (the same set, every section coordinate among them: checked here, InvalidArgument if not).
  // `param` is the continued parameter's index. The model must outlive this object.
  ShootingSegments(const HybridModel& model, const StrideMapOptions& segment_map, int segments,
                   bool exact, double parameter_step, int param);

  int segments() const { return segments_; }
  int dimension() const { return segments_ * n_; }
  // "theta", ..., then "theta@1", ... for x_1, and so on.
  std::vector<std::string> UnknownNames() const;
  // Strides simulated by the segments (residuals and Jacobians).
  long WorkCount() const;

  // F(X, lambda) at parameters p (the continued one set to lambda), non-free coordinates of
  // every segment start from y_base, segment 0 in discrete state z.
  EvalStatus Residual(const Eigen::VectorXd& x, const Eigen::VectorXd& y_base,
                      const Eigen::VectorXd& z, const Eigen::VectorXd& p, Eigen::VectorXd* residual);
  EvalStatus Jacobian(const Eigen::VectorXd& x, const Eigen::VectorXd& y_base,
                      const Eigen::VectorXd& z, const Eigen::VectorXd& p, Eigen::MatrixXd* jacobian);
  // The map's multipliers from a Jacobian of F (this one's or the continuation's differences):
  // eig(A_{N-1} ... A_0), sorted by decreasing modulus.
  Eigen::VectorXcd Multipliers(const Eigen::MatrixXd& jacobian) const;

 private:
  // Every segment's stride from X (and with `derivatives` its Jacobian); false if one failed.
  bool Chain(const Eigen::VectorXd& x, const Eigen::VectorXd& y_base, const Eigen::VectorXd& z,
             const Eigen::VectorXd& p, bool derivatives);

  StrideMap map_;
  StrideJacobian jacobian_;
  int segments_, n_;
  std::vector<int> lambda_column_;
  std::vector<StrideResult> strides_;
  std::vector<StrideJacobianResult> derivatives_;
  Eigen::VectorXd y_, p_unused_, zk_;
};

}  // namespace hybridgait
