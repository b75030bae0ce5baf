// Internal to the cycles layer: the periodic orbit by multiple shooting (CycleOptions::shooting).
//
// The stride map of `strides` strides is cut into N segments of strides / N whole strides each.
// Segment k starts on the section at its own unknowns x_k (the free states; the other coordinates
// as in the guess, completed on the section) in the discrete state the guess's strides reach at
// its start, and is one application of a stride map of strides / N strides. The equations are
//
//   junction k (k = 0..N-2):  end_k(free states)     - x_{k+1}          = 0
//   closing:                  end_{N-1}(periodic)     - start_0(periodic) = 0,
//
// each a Ceres residual block on the two segments it joins, so the Jacobian is block bidiagonal
// (plus the closing corner) and each segment's block comes from its own stride Jacobian (exact
// sensitivities or central differences, StrideJacobian). A long unstable stride is thus split into
// short, well-conditioned pieces; at a solution the chained stride map from x_0 has the same fixed
// point as single shooting. Every section coordinate must be free (a coordinate not free would be
// reset to the guess's value at every junction), and there are no free parameters.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <ceres/ceres.h>
#include <Eigen/Core>

#include "hybridgait/cycles/cycle.h"
#include "hybridgait/poincare/stride_jacobian.h"
#include "hybridgait/poincare/stride_map.h"

namespace hybridgait::cycles_internal {

// What a multiple-shooting search ends with.
struct ShootingOutcome {
  bool fell_from_guess = false;      // the guess's first segment failed: nothing was solved
  ceres::Solver::Summary summary;    // Ceres' (when it ran)
  int iterations = 0;
  Eigen::VectorXd x0;                // the first segment's unknowns: the cycle's free states
  Eigen::MatrixXd starts;            // N x n: every segment's unknowns, row k for segment k
  Eigen::VectorXd residuals;         // junctions, then closing, at the final point
  std::vector<std::string> residual_names;  // "theta@1" (junction 1), then the periodic states
  double scaled_residual = 0;        // max |r_i| / max(1, |ref_i|) at the final point
  double rcond = 1;                  // of the assembled Jacobian at the final point (1 if none)
  bool any_failure = false;          // some segment failed during the search
  std::string last_failure;
};

class MultipleShooting {
 public:
  // `segment_map` has strides / segments strides; `jacobian` is on it. Both must outlive this.
  // Throws InvalidArgument if a section coordinate is not free or there are free parameters.
  MultipleShooting(StrideMap& segment_map, StrideJacobian& jacobian, const CycleOptions& options,
                   int segments);
  ~MultipleShooting();
  MultipleShooting(const MultipleShooting&) = delete;
  MultipleShooting& operator=(const MultipleShooting&) = delete;

  // From the guess y_base (completed), z, p: the segments start along the guess's own strides (a
  // segment after one that fails starts at the guess again, in the guess's discrete state).
  ShootingOutcome Solve(const Eigen::VectorXd& y_base, const Eigen::VectorXd& z,
                        const Eigen::VectorXd& p);

  int segments() const { return segments_; }

  class Segments;  // the segments' strides and Jacobians, cached by their start

 private:
  StrideMap& map_;
  StrideJacobian& jacobian_;
  const CycleOptions& options_;
  int segments_;
};

}  // namespace hybridgait::cycles_internal
