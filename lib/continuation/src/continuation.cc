// Continue and Resume: the set-up they share (checked options, a named branch, the engine and the
// tracer, the first point corrected with the parameter fixed), then the tracer follows the branch.
#include "hybridgait/continuation/continuation.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <utility>

#include "continuation_engine.h"
#include "hybridgait/core/errors.h"

namespace hybridgait {

namespace {

using continuation_internal::Correction;
using continuation_internal::Engine;
using continuation_internal::Tracer;
using Eigen::MatrixXd;
using Eigen::VectorXd;

// Outputs named `from_names` rearranged to `to_names` (NaN for a name `from_names` lacks).
VectorXd MatchOutputs(const std::vector<std::string>& from_names, const VectorXd& values,
                      const std::vector<std::string>& to_names) {
  VectorXd out = VectorXd::Constant(static_cast<Eigen::Index>(to_names.size()),
                                    std::numeric_limits<double>::quiet_NaN());
  for (size_t i = 0; i < to_names.size(); ++i) {
    const auto it = std::find(from_names.begin(), from_names.end(), to_names[i]);
    const auto j = static_cast<Eigen::Index>(it - from_names.begin());
    if (it != from_names.end() && j < values.size()) out(static_cast<Eigen::Index>(i)) = values(j);
  }
  return out;
}

// One run of Continue or Resume: the result (named after the problem, with the options it runs
// with), the engine and the tracer that work on it, and the problem's stride count at the start.
class Session {
 public:
  Session(ContinuationProblem& problem, const ContinuationOptions& options,
          const ContinuationCallback& callback, const ContinuationGuard& guard = {})
      : problem_(problem), guard_(guard), work0_(problem.WorkCount()) {
    std::string why;
    if (!options.IsValid(&why)) throw InvalidArgument(why);
    r_.options = options;
    Branch& b = r_.branch;
    b.parameter = problem.ParameterName();
    b.unknown_names = problem.UnknownNames();
    b.state_names = problem.StateNames();
    b.output_names = problem.OutputNames();
    b.parameter_weight = options.parameter_weight;
    engine_ = std::make_unique<Engine>(problem, r_.options, &r_.counters);
    tracer_ = std::make_unique<Tracer>(engine_.get(), &r_, callback, guard_);
  }

  ContinuationResult& result() { return r_; }
  Tracer& tracer() { return *tracer_; }

  // Corrects x onto F = 0 with the parameter fixed at lambda and makes it a branch point whose
  // tangent points along `orient` (in the scaled space); *jac is F's Jacobian there. False with
  // *why if it does not correct.
  bool CorrectAt(const VectorXd& x, double lambda, const VectorXd& orient, BranchPoint* p,
                 MatrixXd* jac, std::string* why) {
    Engine& e = *engine_;
    const int n = e.n();
    VectorXd en = VectorXd::Zero(n + 1);
    en(n) = 1;
    Correction c = e.Correct(e.Scaled(x, lambda), en, e.w() * lambda, &lambda, nullptr);
    *why = c.why;
    return c.ok && e.MakePoint(c, &lambda, orient, p, jac, why);
  }
  // The unit vector of the parameter in the scaled space, times `direction`.
  VectorXd ParameterDirection(double direction) const {
    VectorXd en = VectorXd::Zero(engine_->n() + 1);
    en(engine_->n()) = direction;
    return en;
  }
  VectorXd Scaled(const VectorXd& x, double lambda) const { return engine_->Scaled(x, lambda); }

  // The result, with the strides this run simulated.
  ContinuationResult Finish() {
    if (work0_ >= 0) r_.counters.problem_work = problem_.WorkCount() - work0_;
    return std::move(r_);
  }

 private:
  ContinuationProblem& problem_;
  ContinuationGuard guard_;
  long work0_;
  ContinuationResult r_;
  std::unique_ptr<Engine> engine_;
  std::unique_ptr<Tracer> tracer_;
};

}  // namespace

ContinuationResult Continue(ContinuationProblem& problem, const Eigen::VectorXd& x0, double lambda0,
                            const ContinuationOptions& options,
                            const ContinuationCallback& callback,
                            const ContinuationGuard& guard) {
  Session session(problem, options, callback, guard);
  const int n = problem.dimension();
  Require(n >= 1, "Continue: problem dimension is " + std::to_string(n) + "; it must be >= 1");
  Require(x0.size() == n, "Continue: x0 has " + std::to_string(x0.size()) +
                              " entries but the problem has " + std::to_string(n) + " unknowns (" +
                              JoinNames(problem.UnknownNames()) + ")");
  Require(x0.allFinite(), "Continue: x0 is not finite");
  Require(std::isfinite(lambda0),
          "Continue: the start value of " + problem.ParameterName() + " is not finite");
  Require(lambda0 != options.target, "Continue: the start value of " + problem.ParameterName() +
                                         " equals the target " + NumberForMessage(options.target) +
                                         "; set options.target to another value");

  ContinuationResult& r = session.result();
  const int dir = options.initial_direction != 0 ? options.initial_direction
                                                 : (options.target > lambda0 ? 1 : -1);
  BranchPoint p0;
  MatrixXd jac;
  std::string why;
  if (session.CorrectAt(x0, lambda0, session.ParameterDirection(dir), &p0, &jac, &why)) {
    r.branch.points.push_back(std::move(p0));
    r.counters.points = 1;
    if (callback && !callback(r.branch)) {
      session.tracer().Finish(ContinuationStatus::kStopped,
                              "stopped by the callback at the start point");
    } else {
      session.tracer().Run(options.initial_step, jac, 1);
    }
  } else {
    r.status = ContinuationStatus::kNoStartPoint;
    r.message = "no solution at the start " + problem.ParameterName() + " = " +
                NumberForMessage(lambda0) + ": " + why;
  }
  return session.Finish();
}

ContinuationResult Resume(ContinuationProblem& problem, const Branch& saved,
                          const ContinuationOptions& options,
                          const ContinuationCallback& callback) {
  Session session(problem, options, callback);
  const int n = problem.dimension();
  Require(saved.points.size() >= 2, "Resume: the saved branch has " +
                                        std::to_string(saved.points.size()) +
                                        " points; at least two are needed to continue");
  Require(saved.parameter == problem.ParameterName(),
          "Resume: the saved branch continues '" + saved.parameter +
              "' but the problem's parameter is '" + problem.ParameterName() + "'");
  Require(saved.unknown_names == problem.UnknownNames(),
          "Resume: the saved branch's unknowns (" + JoinNames(saved.unknown_names) +
              ") differ from the problem's (" + JoinNames(problem.UnknownNames()) + ")");
  for (const BranchPoint& p : saved.points) {
    Require(p.x.size() == n && p.x.allFinite() && std::isfinite(p.parameter),
            "Resume: a saved point has " + std::to_string(p.x.size()) +
                " unknowns or non-finite values; expected " + std::to_string(n) + " finite values");
  }

  ContinuationResult& r = session.result();
  r.branch.points = saved.points;
  r.branch.bifurcations = saved.bifurcations;
  if (saved.output_names != r.branch.output_names) {
    for (BranchPoint& p : r.branch.points) {
      p.data.outputs = MatchOutputs(saved.output_names, p.data.outputs, r.branch.output_names);
    }
    for (Bifurcation& f : r.branch.bifurcations) {
      f.data.outputs = MatchOutputs(saved.output_names, f.data.outputs, r.branch.output_names);
    }
  }

  BranchPoint& last = r.branch.points.back();
  const BranchPoint& prev = r.branch.points[r.branch.points.size() - 2];
  if (last.parameter == options.target) {
    r.status = ContinuationStatus::kReachedEnd;
    r.message = "the saved branch already ends at the target " + problem.ParameterName() + " = " +
                NumberForMessage(options.target);
    return session.Finish();
  }
  // Re-correct the last point (the problem's settings may differ from the saving run's) and take
  // its tangent along the secant from the point before it.
  const VectorXd secant =
      session.Scaled(last.x, last.parameter) - session.Scaled(prev.x, prev.parameter);
  const double lambda = last.parameter;
  BranchPoint fresh;
  MatrixXd jac;
  std::string why;
  if (!session.CorrectAt(last.x, lambda, secant, &fresh, &jac, &why)) {
    r.status = ContinuationStatus::kNoStartPoint;
    r.message = "cannot resume: the last saved point (" + problem.ParameterName() + " = " +
                NumberForMessage(lambda) + ") does not correct: " + why;
  } else {
    fresh.arclength = last.arclength;
    fresh.step = last.step;
    last = std::move(fresh);
    const double ds = std::clamp(secant.norm(), options.min_step, options.max_step);
    session.tracer().Run(ds, jac, 0);
  }
  return session.Finish();
}

}  // namespace hybridgait
