// Two-parameter continuation of a codimension-one bifurcation of a gait: the curve in the plane of
// two parameters (p1, p2) along which a limit cycle has a fold (a multiplier +1), a period
// doubling (-1) or a Neimark-Sacker point (a complex pair e^{+-i theta} on the unit circle).
//
// Method: a minimally augmented system (Govaerts, "Numerical Methods for Bifurcations of Dynamical
// Equilibria", SIAM 2000, ch. 4; Kuznetsov, "Elements of Applied Bifurcation Theory", 3rd ed.,
// ch. 10.3). With F(x; p1, p2) = P(x) - x the periodicity residual on the free states and
// A = dP/dx = F_x + I the stride map's Jacobian (exact, from sensitivities and saltation matrices),
// the unknowns are u = (x, p2) (and kappa = cos theta for Neimark-Sacker), the continued
// parameter is p1, and the equations are
//   F(x; p1, p2) = 0,   g(x; p1, p2) = 0,
// where g comes from a bordered linear system of M = A - I (fold), A + I (period doubling) or
// A^2 - 2 kappa A + I (Neimark-Sacker, two entries of a 2 x 2 bordered block):
//   [M  b; c^T 0] [v; g] = [0; 1]   and, transposed, [M^T c; b^T 0] [w; g] = [0; 1],
// so that g = 0 exactly where M is singular, and its derivatives are g_z = -w^T M_z v. The
// second derivatives in M_z are directional: w^T A_z v is the derivative along v of the row
// w^T F_z, taken by one forward difference of the exact stride Jacobian from x to x + eps v, so
// a Jacobian of the augmented system costs two exact stride Jacobians (fold, period doubling),
// the point's own shared with its residual; the corrector's converged point reuses the gradients
// of its last iterate (within the difference step), so that its Jacobian costs no more strides.
// The borders b, c are the adjoint and direct null vectors at the last accepted point.
//
// Codimension-two points along the curve are detected by sign changes between consecutive
// points of test functions computed at every point (from the multipliers other than the critical
// one, and from the normal-form coefficients of the fold and the flip by finite differences of
// the stride map along the null vectors, times p . q of the unit null vectors so that they stay
// finite at the 1:1 and 1:2 resonances): cusp, generalized flip, 1:1 and 1:2 resonances,
// fold-flip, fold-Neimark-Sacker, flip-Neimark-Sacker, and the strong resonances 1:3 and 1:4 on a
// Neimark-Sacker curve. Each is then located: a safeguarded secant (Illinois) on the test
// function along the chord between the two points, each trial point corrected onto the curve
// by the continuation engine's corrector (the augmented system with a hyperplane across the
// chord), until two consecutive trial points agree within codim2_tolerance in both parameters
// and in the arclength along the chord (in the scaled unknowns x, p2 / scale, p1 / scale). The
// linear interpolation between the two points is kept beside the located point.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "hybridgait/continuation/continuation.h"
#include "hybridgait/core/model.h"
#include "hybridgait/poincare/stride_map.h"

namespace hybridgait {

struct BifurcationCurveOptions {
  BifurcationType type = BifurcationType::kPeriodDoubling;
  std::string parameter;  // p1: continued (the curve's lambda)
  std::string second;     // p2: free along the curve
  // Simulator options, strides per map and free / periodic states (default: the model's section;
  // free and periodic must be the same states).
  StrideMapOptions stride_map;
  // Step of the forward directional difference of the stride Jacobian (second derivatives),
  // relative to the size of the free states: eps = step * max(1, |x|).
  double direction_step = 1e-5;
  // Step of the normal-form coefficients' differences along the null vectors, relative likewise.
  double normal_form_step = 1e-3;
  // Codimension-two points are located until consecutive secant iterates differ by at most this
  // in both parameters (absolute, in their own units) and in the arclength along the chord.
  double codim2_tolerance = 1e-8;

  bool IsValid(std::string* why) const;
};

// The minimally augmented system as a continuation problem: unknowns (x, p2 / s2 [, kappa]) with
// s2 the second parameter's scale (ParameterScale), so that the arclength weighs both parameters
// on their own scales; lambda = p1.
class BifurcationCurveProblem : public ContinuationProblem {
 public:
  // As LimitCycleProblem's: all parameters in layout order (p1 and p2 are overwritten by the
  // unknowns), the base section state whose non-free coordinates are kept, the discrete state.
  // Throws UnknownName / InvalidArgument on unknown names or invalid options.
  BifurcationCurveProblem(const HybridModel& model, const BifurcationCurveOptions& options,
                          const Eigen::VectorXd& parameters, const Eigen::VectorXd& base_state,
                          const Eigen::VectorXd& discrete_state);
  ~BifurcationCurveProblem() override;

  int dimension() const override;
  std::vector<std::string> UnknownNames() const override;
  std::string ParameterName() const override { return options_.parameter; }
  std::vector<std::string> StateNames() const override;
  std::vector<std::string> OutputNames() const override;

  EvalStatus Residual(const Eigen::VectorXd& u, double p1, Eigen::VectorXd* residual) override;
  EvalStatus Jacobian(const Eigen::VectorXd& u, double p1, Eigen::MatrixXd* jacobian) override;
  // All n multipliers of the stride map at the point (eig A), by decreasing modulus.
  EvalStatus Multipliers(const Eigen::VectorXd& u, double p1, const Eigen::MatrixXd& jacobian,
                         Eigen::VectorXcd* multipliers) override;
  // The completed section state and stride outputs; also takes the point's null vectors as the
  // borders for the points that follow.
  EvalStatus Describe(const Eigen::VectorXd& u, double p1, PointData* data) override;
  long WorkCount() const override;

  // The unknowns at a bifurcation point (x, p2) of the type, located on a one-parameter branch;
  // sets the borders (and kappa's start value for Neimark-Sacker) from the null vectors of M there.
  // Returns false with *why if M has no (nearly) singular direction there.
  bool Start(const Eigen::VectorXd& x, double p2, double p1, Eigen::VectorXd* u, std::string* why);

  // p2 and (Neimark-Sacker) kappa from unknowns u.
  double SecondParameter(const Eigen::VectorXd& u) const;
  double Kappa(const Eigen::VectorXd& u) const;
  // The free states from unknowns u.
  Eigen::VectorXd FreeStates(const Eigen::VectorXd& u) const;
  // The normal-form coefficient at a point: fold a = <w, B(v, v)> / 2, period doubling
  // c = <w, C(v,v,v)> / 6 + <w, B(v, (I - A)^-1 B(v, v))> / 2 (w^T v = 1); NaN for
  // Neimark-Sacker or where a stride fails. The fold's sign depends on the null vector's
  // orientation: with `orientation` given and non-empty ([q; p], 2n), the unit null vectors q of
  // M and p of M^T are taken along its halves (q . head >= 0, p . tail >= 0), and *orientation
  // is set to [q; p], so that consecutive points share one orientation. `test`, if given, is
  // set to the same coefficient with w replaced by the unit p, i.e. the coefficient times p . q:
  // the test function of the cusp and the generalized flip, finite where the coefficient is not
  // (p . q = 0 at a 1:1 resonance on a fold curve, a 1:2 resonance on a period-doubling curve,
  // where the coefficient changes sign through infinity while the test keeps its sign).
  double NormalFormCoefficient(const Eigen::VectorXd& u, double p1,
                               Eigen::VectorXd* orientation = nullptr, double* test = nullptr);
  // Sets the borders from the singular vectors of the test matrix at (u, p1) (as Start does);
  // false where the stride fails.
  bool SetBordersAt(const Eigen::VectorXd& u, double p1);
  double parameter_scale() const { return s1_; }

  const HybridModel& model() const { return model_; }
  int num_free() const { return n_; }
  double second_scale() const { return s2_; }

 private:
  struct Point;
  bool Evaluate(const Eigen::VectorXd& u, double p1, bool with_second_derivatives);
  bool SolveBordered();      // V, W, G of the cached point with the current borders
  Eigen::MatrixXd TestMatrix(const Eigen::MatrixXd& A, double kappa) const;  // M
  bool SecondDerivatives();  // the cached point's test-function gradients
  void Invalidate();         // forget the cached point and gradients (the borders changed)
  bool StrideJacobianAt(const Eigen::VectorXd& x, double p1, double p2, Eigen::VectorXd* f,
                        Eigen::MatrixXd* jac);
  bool MapAt(const Eigen::VectorXd& x, double p1, double p2, Eigen::VectorXd* f);
  Eigen::VectorXd Parameters(double p1, double p2) const;
  double NormalFormWithUnitVectors(const Eigen::VectorXd& u, double p1, const Eigen::VectorXd& q,
                                   const Eigen::VectorXd& p);

  const HybridModel& model_;
  BifurcationCurveOptions options_;
  int p1_ = -1, p2_ = -1, n_ = 0;
  double s1_ = 1, s2_ = 1;
  Eigen::VectorXd p_, y_base_, z_;
  std::unique_ptr<StrideMap> map_;
  std::unique_ptr<class StrideJacobian> jacobian_;
  std::unique_ptr<Point> point_;
  Eigen::MatrixXd b_, c_;  // borders, n x k (k = 1, or 2 for Neimark-Sacker)
  int g_rows_[2] = {0, 1}, g_cols_[2] = {0, 1};  // Neimark-Sacker: the two entries of G used
  long one_pass_strides0_ = 0;
};

// A codimension-two point met along a curve.
struct CodimTwoPoint {
  // "cusp", "generalized_flip", "resonance_1_1", "resonance_1_2", "resonance_1_3",
  // "resonance_1_4", "fold_flip", "fold_neimark_sacker", "flip_neimark_sacker"
  std::string type;
  // Located: p1 and p2 of the point on the curve where the test function vanishes, its
  // completed section state, all multipliers (by decreasing modulus) and kappa (Neimark-Sacker;
  // NaN otherwise). Not located (the secant failed, `message` says why): the interpolated values,
  // with an empty state and no multipliers.
  bool located = false;
  double parameter = 0;  // p1
  double second = 0;     // p2
  Eigen::VectorXd state;
  Eigen::VectorXcd multipliers;
  double kappa = 0;
  int iterations = 0;    // secant iterations (each a correction onto the curve)
  std::string message;
  // The linear interpolation of the test function between points index and index + 1.
  double interpolated_parameter = 0, interpolated_second = 0;
  int index = 0;                                 // the point before the sign change
  double parameter_low = 0, parameter_high = 0;  // p1 at the two points
};

struct BifurcationCurvePoint {
  double parameter = 0;  // p1
  double second = 0;     // p2
  double kappa = 0;      // Neimark-Sacker: cos theta of the critical pair (NaN otherwise)
  Eigen::VectorXd state;     // completed section state
  Eigen::VectorXd outputs;   // stride outputs (the model's names)
  Eigen::VectorXcd multipliers;  // all of eig(A), by decreasing modulus
  double normal_form = 0;    // BifurcationCurveProblem::NormalFormCoefficient (NaN for NS)
  // Its test function (NormalFormCoefficient's `test`): the sign of the cusp / generalized flip.
  double normal_form_test = 0;
  double residual_norm = 0;
  double arclength = 0;
};

struct BifurcationCurveResult {
  ContinuationStatus status = ContinuationStatus::kNoStartPoint;
  std::string message;
  BifurcationType type = BifurcationType::kPeriodDoubling;
  std::string parameter, second;
  std::vector<std::string> state_names, output_names;
  // The bifurcation found on the one-parameter branch in p2 at the start value of p1.
  Bifurcation start;
  std::vector<BifurcationCurvePoint> points;
  std::vector<CodimTwoPoint> codim2;
  ContinuationCounters counters;         // the curve's continuation
  long start_branch_strides = 0;         // strides of the search for the start point
};

struct BifurcationCurveSearch {
  // Where the one-parameter branch in p2 (at p1's start value) is searched: from the cycle at
  // p2's start value towards `near` first (if given), then the other way, each up to the
  // parameter's bounds (or start +- span * scale where it is unbounded), max_points each; the
  // bifurcation of the type nearest `near` (default: nearest p2's start value) starts the curve.
  std::optional<double> near;
  double span = 10;
  int max_points = 200;
};

// Finds the cycle from `state_guess` at `parameters` (p1, p2 at their values there), locates the
// bifurcation of options.type on the branch in p2, then follows the curve as p1 goes to
// `continuation.target`. Throws InvalidArgument / UnknownName on bad input (p1 == p2, unknown
// names, a target equal to p1's start value); a numerical failure (no start cycle, no bifurcation
// of the type in p2, a lost curve) is the status and message.
BifurcationCurveResult ContinueBifurcationCurve(const HybridModel& model,
                                                const BifurcationCurveOptions& options,
                                                const Eigen::VectorXd& parameters,
                                                const Eigen::VectorXd& state_guess,
                                                const Eigen::VectorXd& discrete_state,
                                                const ContinuationOptions& continuation,
                                                const BifurcationCurveSearch& search = {});

}  // namespace hybridgait
