// A quasi-Newton minimizer in a box for objectives that do not exist everywhere: projected BFGS
// whose steps are bounded by a trust radius (max norm) and whose line search halves a step at a
// point without a value, instead of being shown a penalty there.
//
// It is the optimizer of `optimize --algorithm bfgs` (the inner periodic solve): a point whose
// cycle search fails lies beyond the edge of the region where gaits exist, which no bound states.
// NLopt's gradient algorithms take such a point's penalty for a value, so their quasi-Newton
// models are spoiled by it (or their steps cut to a tenth); here the failed step is halved and
// the trust radius shrunk to the longest step that had a value, so that later steps stay inside
// the region found so far, and the curvature is learned from points with values only.
#pragma once

#include <functional>

#include <Eigen/Core>

namespace hybridgait {

// The objective at x: false where it has no value (then *f is not used).
using BoxValue = std::function<bool(const Eigen::VectorXd& x, double* f)>;
// Its gradient at the point last valued: false where it has none.
using BoxGradient = std::function<bool(const Eigen::VectorXd& x, Eigen::VectorXd* g)>;

struct BoxBfgsOptions {
  int max_evaluations = 100;     // values asked (gradients at a valued point are not counted)
  double initial_radius = 0.1;   // the first trust radius, in the box's units (max norm)
  double max_radius = 0.5;       // the radius never grows beyond this
  double xtol_rel = 1e-8;        // stop when a step is below this relative to max(|x|, 1)
  double ftol_rel = 1e-9;        // stop when an accepted step lowers f by less than this, relative
  double gtol = 1e-12;           // stop when the projected gradient's max norm is below this
  int max_halvings = 30;         // reductions of one line search before it gives up
};

enum class BoxBfgsStop {
  kGradient,     // the projected gradient vanished
  kFtol,         // the objective changed less than ftol_rel
  kXtol,         // the step (or the line search's last trial step) fell below xtol_rel
  kMaxEvaluations,
  kNoStartValue,  // no value or gradient at the start
};

struct BoxBfgsResult {
  BoxBfgsStop stop = BoxBfgsStop::kNoStartValue;
  Eigen::VectorXd x;  // the best point (the last accepted iterate)
  double f = 0;
  int evaluations = 0;  // values asked
  int failed = 0;       // of them, points without a value
  int iterations = 0;   // accepted steps
};

// Minimizes f over lo <= x <= hi from x0 (clamped into the box).
BoxBfgsResult MinimizeBoxBfgs(const BoxValue& value, const BoxGradient& gradient,
                              const Eigen::VectorXd& x0, const Eigen::VectorXd& lo,
                              const Eigen::VectorXd& hi, const BoxBfgsOptions& options);

}  // namespace hybridgait
