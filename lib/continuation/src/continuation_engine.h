// Internal to the continuation layer (not installed): the engine that works in the scaled space
// u = (x, w lambda) -- residuals, Jacobians, tangents, corrections onto the branch, branch points
// (continuation_engine.cc, corrector.cc) -- and the tracer that follows a branch (tracer.cc) and
// detects and locates bifurcations on it (bifurcation_location.cc). Continue and Resume
// (continuation.cc) set both up.
#pragma once

#include <string>

#include <Eigen/Core>

#include "hybridgait/continuation/continuation.h"

namespace hybridgait::continuation_internal {

using Eigen::MatrixXd;
using Eigen::VectorXd;

// Outcome of one correction onto F = 0 plus one linear constraint a . u = b.
struct Correction {
  bool ok = false;
  VectorXd u;  // scaled (x, w lambda)
  VectorXd f;  // F at u
  int iterations = 0;
  int fresh_jacobians = 0;  // of a chord correction: Jacobians taken where it did not contract
  double residual = 0;      // max |F_i|
  std::string why;      // reason of a failure
  // F's Jacobian (n x (n+1), scaled u) at u or within the residual tolerance of it, when the
  // corrector took it there (a chord correction's last step); else empty.
  MatrixXd jacobian;
};

// Values of the bifurcation test functions at one point.
struct TestValues {
  double fold = 0;  // lambda component of the tangent
  bool has_mu = false;
  double pd = 0;  // Re prod (1 + mu_i)
  double ns = 0;  // Re prod_{i<j} (mu_i mu_j - 1)
  double bp = 0;  // Re prod (mu_i - 1) = det(dP/dx - I): branch points (and folds)
  int real_below_minus_one = 0;
  int complex_outside = 0;
};

// The continuation engine: works in the scaled space u = (x, w lambda), where arclengths and
// tangents are measured, so that one weight balances the parameter against the state.
class Engine {
 public:
  Engine(ContinuationProblem& problem, const ContinuationOptions& options,
         ContinuationCounters* counters)
      : problem_(problem),
        o_(options),
        c_(counters),
        n_(problem.dimension()),
        num_outputs_(static_cast<Eigen::Index>(problem.OutputNames().size())),
        w_(options.parameter_weight) {}

  int n() const { return n_; }
  double w() const { return w_; }

  VectorXd Scaled(const VectorXd& x, double lambda) const {
    VectorXd u(n_ + 1);
    u.head(n_) = x;
    u(n_) = w_ * lambda;
    return u;
  }
  double Lambda(const VectorXd& u) const { return u(n_) / w_; }

  // F at u; lambda is `pinned` if given (so that a point corrected with lambda fixed carries that
  // value bit for bit), else u(n) / w.
  bool EvalF(const VectorXd& u, const double* pinned, VectorXd* f);

  // Jacobian of F w.r.t. the scaled u (n x (n+1)); exact from the problem if it has one, else by
  // finite differences (f0 = F(u) is used by forward differences).
  bool EvalJ(const VectorXd& u, const double* pinned, const VectorXd& f0, MatrixXd* jac);

  // Unit null vector of jac (n x (n+1)), oriented so that t . orient >= 0. False if jac does not
  // have full rank n (then the tangent is not unique: a branch point or a singular problem).
  static bool Tangent(const MatrixXd& jac, const VectorXd& orient, VectorXd* t);

  // Corrects `guess` onto F(u) = 0, a . u = b (corrector.cc). `nearby_jacobian`, if given, is
  // F's Jacobian at a nearby point (the previous point of the branch, a bracket's end). Where
  // the Jacobian is taken by differences (2 (n + 1) residuals), Newton iterates with it (a chord
  // iteration, one residual per iteration) and takes a fresh Jacobian only where that stops
  // contracting; where the problem gives its Jacobian (about one residual's cost), it serves the
  // first iteration and every later one takes a fresh Jacobian (Newton's quadratic convergence).
  Correction Correct(const VectorXd& guess, const VectorXd& a, double b, const double* pinned,
                     const MatrixXd* nearby_jacobian);

  // A branch point at the corrected u: Jacobian (the correction's if it kept one), tangent
  // oriented along `orient`, multipliers, described data. False (with *why) if the Jacobian has no unique null vector.
  bool MakePoint(const Correction& c, const double* pinned, const VectorXd& orient, BranchPoint* p,
                 MatrixXd* jac, std::string* why);

  // The bifurcation test functions at p.
  TestValues Tests(const BranchPoint& p) const;

  // "<parameter> = <value>" for messages.
  std::string Where(const VectorXd& u, const double* pinned) const;

  const ContinuationOptions& options() const { return o_; }
  ContinuationProblem& problem() { return problem_; }
  ContinuationCounters* counters() { return c_; }

 private:
  Correction CorrectNewton(const VectorXd& guess, const VectorXd& a, double b, const double* pinned,
                           const MatrixXd* nearby_jacobian);
  // One Newton step from a converged chord correction, with its Jacobian kept in c.
  void Polish(const VectorXd& a, double b, const double* pinned, Correction* c);
  Correction CorrectCeres(const VectorXd& guess, const VectorXd& a, double b, const double* pinned);

  ContinuationProblem& problem_;
  const ContinuationOptions& o_;
  ContinuationCounters* c_;
  int n_;
  Eigen::Index num_outputs_;
  double w_;
  bool differenced_jacobian_ = false;  // the last EvalJ took differences (no Jacobian given)
};

// Follows a branch whose last point is already in result->branch (with its tangent), detecting
// and locating bifurcations between consecutive points.
class Tracer {
 public:
  Tracer(Engine* engine, ContinuationResult* result, const ContinuationCallback& callback,
         const ContinuationGuard& guard)
      : e_(*engine), r_(*result), o_(engine->options()), callback_(callback), guard_(guard) {}

  // Steps from the last point with arclength step ds until the target, max_points (counting
  // points_done already made by this run) or the loss of the branch; last_jacobian is F's
  // Jacobian at the last point.
  void Run(double ds, MatrixXd last_jacobian, long points_done);
  // Sets the result's status and message (and calls the callback once more at the target).
  void Finish(ContinuationStatus status, std::string message);

 private:
  // Detects bifurcations between point k (in the branch) and the new point p at arclength s1
  // from it, and locates each; jk and jp are F's Jacobians at the two points.
  void Detect(int k, const BranchPoint& p, double s1, const MatrixXd& jk, const MatrixXd& jp);
  // The corrected point at arclength s from point k (along its tangent), for s in (0, s1), and
  // its Jacobian; `nearby` is the Jacobian at a point near it (for the chord corrector, unless
  // near_branch_point).
  bool PointAt(int k, const BranchPoint& p1, double s1, double s, const MatrixXd& nearby,
               bool near_branch_point, BranchPoint* q, MatrixXd* jq);
  // Safeguarded secant (Brent's rule: a secant step must at least halve the step before the
  // last, else the bracket is bisected) on the test function in the arclength s from point k,
  // closing the bracket with a point just inside it once the secant has converged.
  void Locate(BifurcationType type, int k, const BranchPoint& p1, double s1, const MatrixXd& jk,
              const MatrixXd& jp);

  Engine& e_;
  ContinuationResult& r_;
  const ContinuationOptions& o_;
  const ContinuationCallback& callback_;
  const ContinuationGuard& guard_;
};

}  // namespace hybridgait::continuation_internal
