#include "hybridgait/continuation/continuation.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <utility>

#include <Eigen/Dense>
#include <ceres/ceres.h>

#include "hybridgait/core/errors.h"

namespace hybridgait {

const char* ToString(CorrectorMethod m) {
  switch (m) {
    case CorrectorMethod::kNewton: return "newton";
    case CorrectorMethod::kCeres: return "ceres";
  }
  return "unknown";
}

const char* ToString(ContinuationStatus s) {
  switch (s) {
    case ContinuationStatus::kReachedEnd: return "reached_end";
    case ContinuationStatus::kMaxPoints: return "max_points";
    case ContinuationStatus::kLostBranch: return "lost_branch";
    case ContinuationStatus::kNoStartPoint: return "no_start_point";
    case ContinuationStatus::kStopped: return "stopped";
  }
  return "unknown";
}

const char* ToString(BifurcationType t) {
  switch (t) {
    case BifurcationType::kFold: return "fold";
    case BifurcationType::kPeriodDoubling: return "period_doubling";
    case BifurcationType::kNeimarkSacker: return "neimark_sacker";
  }
  return "unknown";
}

BifurcationType BifurcationTypeFromString(const std::string& s) {
  for (BifurcationType t : {BifurcationType::kFold, BifurcationType::kPeriodDoubling,
                            BifurcationType::kNeimarkSacker}) {
    if (s == ToString(t)) return t;
  }
  throw InvalidArgument("unknown bifurcation type '" + s +
                        "'; known: fold, period_doubling, neimark_sacker");
}

double BranchPoint::MaxAbsMultiplier() const {
  if (!has_multipliers || multipliers.size() == 0) return std::numeric_limits<double>::quiet_NaN();
  return multipliers.cwiseAbs().maxCoeff();
}

int Branch::OutputIndex(const std::string& name) const {
  const auto it = std::find(output_names.begin(), output_names.end(), name);
  return it == output_names.end() ? -1 : static_cast<int>(it - output_names.begin());
}

namespace {

// Writes "option = value is out of range; valid: ..., fix: ..." into *why and returns false.
bool Violated(std::string* why, const std::string& option, double value, const std::string& range) {
  if (why != nullptr) {
    *why = "ContinuationOptions::" + option + " = " + NumberForMessage(value) + " is invalid; valid: " + range;
  }
  return false;
}

}  // namespace

bool ContinuationOptions::IsValid(std::string* why) const {
  if (!std::isfinite(target)) {
    return Violated(why, "target", target,
                    "a finite parameter value where the branch should end (set options.target)");
  }
  if (initial_direction < -1 || initial_direction > 1) {
    return Violated(why, "initial_direction", initial_direction, "-1, 0 (towards the target) or +1");
  }
  if (!(min_step > 0) || !std::isfinite(min_step)) {
    return Violated(why, "min_step", min_step, "finite and > 0");
  }
  if (!(max_step >= min_step) || !std::isfinite(max_step)) {
    return Violated(why, "max_step", max_step, ">= min_step = " + NumberForMessage(min_step) + " and finite");
  }
  if (!(initial_step >= min_step && initial_step <= max_step)) {
    return Violated(why, "initial_step", initial_step,
                    "in [min_step, max_step] = [" + NumberForMessage(min_step) + ", " + NumberForMessage(max_step) + "]");
  }
  if (!(step_growth > 1) || !std::isfinite(step_growth)) {
    return Violated(why, "step_growth", step_growth, "finite and > 1");
  }
  if (!(step_shrink > 0 && step_shrink < 1)) {
    return Violated(why, "step_shrink", step_shrink, "in (0, 1)");
  }
  if (easy_iterations < 0) return Violated(why, "easy_iterations", easy_iterations, ">= 0");
  if (!(parameter_weight > 0) || !std::isfinite(parameter_weight)) {
    return Violated(why, "parameter_weight", parameter_weight, "finite and > 0");
  }
  if (max_points < 2) return Violated(why, "max_points", max_points, ">= 2");
  if (max_corrector_iterations < 1) {
    return Violated(why, "max_corrector_iterations", max_corrector_iterations, ">= 1");
  }
  if (!(residual_tolerance > 0) || !std::isfinite(residual_tolerance)) {
    return Violated(why, "residual_tolerance", residual_tolerance, "finite and > 0");
  }
  if (!(max_tangent_angle > 0 && max_tangent_angle <= M_PI)) {
    return Violated(why, "max_tangent_angle", max_tangent_angle, "in (0, pi] rad");
  }
  if (!(fd_step > 0 && fd_step < 1)) return Violated(why, "fd_step", fd_step, "in (0, 1)");
  if (!(bifurcation_tolerance > 0) || !std::isfinite(bifurcation_tolerance)) {
    return Violated(why, "bifurcation_tolerance", bifurcation_tolerance, "finite and > 0");
  }
  if (max_location_iterations < 1) {
    return Violated(why, "max_location_iterations", max_location_iterations, ">= 1");
  }
  if (!(complex_tolerance >= 0) || !std::isfinite(complex_tolerance)) {
    return Violated(why, "complex_tolerance", complex_tolerance, "finite and >= 0");
  }
  return true;
}

namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

// Outcome of one correction onto F = 0 plus one linear constraint a . u = b.
struct Correction {
  bool ok = false;
  VectorXd u;        // scaled (x, w lambda)
  VectorXd f;        // F at u
  int iterations = 0;
  double residual = 0;  // max |F_i|
  std::string why;   // reason of a failure
};

// Values of the bifurcation test functions at one point.
struct TestValues {
  double fold = 0;       // lambda component of the tangent
  bool has_mu = false;
  double pd = 0;         // Re prod (1 + mu_i)
  double ns = 0;         // Re prod_{i<j} (mu_i mu_j - 1)
  int real_below_minus_one = 0;
  int complex_outside = 0;
};

// The continuation engine: works in the scaled space u = (x, w lambda), where arclengths and
// tangents are measured, so that one weight balances the parameter against the state.
class Engine {
 public:
  Engine(ContinuationProblem& problem, const ContinuationOptions& options,
         ContinuationCounters* counters)
      : problem_(problem), o_(options), c_(counters), n_(problem.dimension()),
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
  bool EvalF(const VectorXd& u, const double* pinned, VectorXd* f) {
    ++c_->residual_evaluations;
    f->resize(n_);
    const double lambda = pinned != nullptr ? *pinned : Lambda(u);
    if (problem_.Residual(u.head(n_), lambda, f) != EvalStatus::kOk) return false;
    return f->size() == n_ && f->allFinite();
  }

  // Jacobian of F w.r.t. the scaled u (n x (n+1)); exact from the problem if it has one, else by
  // finite differences (f0 = F(u) is used by forward differences).
  bool EvalJ(const VectorXd& u, const double* pinned, const VectorXd& f0, MatrixXd* jac) {
    ++c_->jacobian_evaluations;
    jac->resize(n_, n_ + 1);
    const double lambda = pinned != nullptr ? *pinned : Lambda(u);
    const EvalStatus s = problem_.Jacobian(u.head(n_), lambda, jac);
    if (s == EvalStatus::kOk) {
      if (jac->rows() != n_ || jac->cols() != n_ + 1 || !jac->allFinite()) return false;
      jac->col(n_) /= w_;
      return true;
    }
    if (s == EvalStatus::kFailed) return false;
    VectorXd up = u, fp(n_), fm(n_);
    for (int j = 0; j <= n_; ++j) {
      const double h = o_.fd_step * std::max(1.0, std::abs(u(j)));
      // With a pinned lambda, perturb around the pinned value (the derivative is the same).
      up = u;
      up(j) = u(j) + h;
      const bool okp = EvalF(up, j == n_ ? nullptr : pinned, &fp);
      if (o_.fd_scheme == FiniteDifferenceScheme::kForward && okp) {
        jac->col(j) = (fp - f0) / h;
        continue;
      }
      up(j) = u(j) - h;
      const bool okm = EvalF(up, j == n_ ? nullptr : pinned, &fm);
      if (okp && okm) {
        jac->col(j) = (fp - fm) / (2 * h);
      } else if (okp) {
        jac->col(j) = (fp - f0) / h;
      } else if (okm) {
        jac->col(j) = (f0 - fm) / h;  // one-sided where the other side cannot be evaluated
      } else {
        return false;
      }
    }
    return true;
  }

  // Unit null vector of jac (n x (n+1)), oriented so that t . orient >= 0. False if jac does not
  // have full rank n (then the tangent is not unique: a branch point or a singular problem).
  static bool Tangent(const MatrixXd& jac, const VectorXd& orient, VectorXd* t) {
    const Eigen::Index n = jac.rows();
    Eigen::ColPivHouseholderQR<MatrixXd> qr(jac.transpose());
    qr.setThreshold(1e-13);
    if (qr.rank() < n) return false;
    MatrixXd q = qr.householderQ();
    *t = q.col(n);
    t->normalize();
    if (t->dot(orient) < 0) *t = -*t;
    return t->allFinite();
  }

  // Corrects `guess` onto F(u) = 0, a . u = b. `first_jacobian`, if given, serves the first
  // iteration (the Jacobian at the previous point: one Jacobian saved per step).
  Correction Correct(const VectorXd& guess, const VectorXd& a, double b, const double* pinned,
                     const MatrixXd* first_jacobian) {
    return o_.corrector == CorrectorMethod::kCeres ? CorrectCeres(guess, a, b, pinned)
                                                   : CorrectNewton(guess, a, b, pinned,
                                                                   first_jacobian);
  }

  Correction CorrectNewton(const VectorXd& guess, const VectorXd& a, double b, const double* pinned,
                           const MatrixXd* first_jacobian) {
    Correction c;
    c.u = guess;
    MatrixXd jac, bordered(n_ + 1, n_ + 1);
    VectorXd rhs(n_ + 1), du(n_ + 1);
    for (int it = 0;; ++it) {
      if (!EvalF(c.u, pinned, &c.f)) {
        c.why = "the residual cannot be evaluated at " + Where(c.u, pinned) +
                (it == 0 ? " (predicted point)" : " (Newton iterate " + std::to_string(it) + ")");
        return c;
      }
      c.residual = c.f.lpNorm<Eigen::Infinity>();
      c.iterations = it;
      if (c.residual <= o_.residual_tolerance) {
        c.ok = true;
        return c;
      }
      if (it == o_.max_corrector_iterations) {
        c.why = "no convergence in " + std::to_string(it) + " Newton iterations (max |F| = " +
                NumberForMessage(c.residual) + " > residual_tolerance " + NumberForMessage(o_.residual_tolerance) + ") at " +
                Where(c.u, pinned);
        return c;
      }
      if (it == 0 && first_jacobian != nullptr) {
        jac = *first_jacobian;
      } else if (!EvalJ(c.u, pinned, c.f, &jac)) {
        c.why = "the Jacobian cannot be evaluated at " + Where(c.u, pinned);
        return c;
      }
      bordered.topRows(n_) = jac;
      bordered.row(n_) = a.transpose();
      rhs.head(n_) = -c.f;
      rhs(n_) = b - a.dot(c.u);
      Eigen::FullPivLU<MatrixXd> lu(bordered);
      if (!lu.isInvertible()) {
        c.why = "singular bordered Jacobian at " + Where(c.u, pinned);
        return c;
      }
      du = lu.solve(rhs);
      if (!du.allFinite()) {
        c.why = "non-finite Newton step at " + Where(c.u, pinned);
        return c;
      }
      ++c_->corrector_iterations;
      c.u += du;
      if (pinned != nullptr) c.u(n_) = w_ * *pinned;
      // A step at round-off level that leaves the residual above tolerance: the tolerance is
      // below the noise of F (e.g. the integrator's), so further iterations cannot help.
      if (du.lpNorm<Eigen::Infinity>() <= 1e-15 * (1 + c.u.lpNorm<Eigen::Infinity>()) && it > 0) {
        if (!EvalF(c.u, pinned, &c.f)) continue;
        c.residual = c.f.lpNorm<Eigen::Infinity>();
        c.iterations = it + 1;
        c.ok = c.residual <= o_.residual_tolerance;
        if (!c.ok) {
          c.why = "Newton stalls at max |F| = " + NumberForMessage(c.residual) + " above residual_tolerance " +
                  NumberForMessage(o_.residual_tolerance) + " (tolerance below the noise of F?) at " +
                  Where(c.u, pinned);
        }
        return c;
      }
    }
  }

  // Ceres on the same n+1 equations: a trust region also rejects steps into regions where F
  // cannot be evaluated (the cost function returns false) instead of failing there.
  class BorderedCost : public ceres::CostFunction {
   public:
    BorderedCost(Engine* engine, const VectorXd& a, double b, const double* pinned)
        : engine_(engine), a_(a), b_(b), pinned_(pinned) {
      set_num_residuals(engine->n() + 1);
      mutable_parameter_block_sizes()->push_back(engine->n() + 1);
    }
    bool Evaluate(double const* const* parameters, double* residuals,
                  double** jacobians) const override {
      const int n = engine_->n();
      VectorXd u = Eigen::Map<const VectorXd>(parameters[0], n + 1);
      if (pinned_ != nullptr) u(n) = engine_->w() * *pinned_;
      VectorXd f;
      if (!engine_->EvalF(u, pinned_, &f)) return false;
      Eigen::Map<VectorXd> r(residuals, n + 1);
      r.head(n) = f;
      r(n) = a_.dot(u) - b_;
      if (jacobians != nullptr && jacobians[0] != nullptr) {
        MatrixXd jac;
        if (!engine_->EvalJ(u, pinned_, f, &jac)) return false;
        Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> out(
            jacobians[0], n + 1, n + 1);
        out.topRows(n) = jac;
        out.row(n) = a_.transpose();
      }
      return true;
    }

   private:
    Engine* engine_;
    VectorXd a_;
    double b_;
    const double* pinned_;
  };

  // Stops Ceres as soon as the residual is below the tolerance (in the 2-norm, which bounds the
  // max norm used by the Newton corrector).
  class ToleranceCallback : public ceres::IterationCallback {
   public:
    explicit ToleranceCallback(double tol) : tol_(tol) {}
    ceres::CallbackReturnType operator()(const ceres::IterationSummary& s) override {
      return std::sqrt(2 * s.cost) <= tol_ ? ceres::SOLVER_TERMINATE_SUCCESSFULLY
                                          : ceres::SOLVER_CONTINUE;
    }

   private:
    double tol_;
  };

  Correction CorrectCeres(const VectorXd& guess, const VectorXd& a, double b, const double* pinned) {
    Correction c;
    c.u = guess;
    ceres::Problem::Options po;
    po.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    ceres::Problem cp(po);
    BorderedCost cost(this, a, b, pinned);
    cp.AddResidualBlock(&cost, nullptr, c.u.data());
    ceres::Solver::Options so;
    so.linear_solver_type = ceres::DENSE_QR;
    so.max_num_iterations = o_.max_corrector_iterations;
    so.function_tolerance = 1e-20;
    so.gradient_tolerance = 1e-30;
    so.parameter_tolerance = 1e-16;
    so.logging_type = ceres::SILENT;
    so.minimizer_progress_to_stdout = false;
    ToleranceCallback callback(o_.residual_tolerance);
    so.callbacks.push_back(&callback);
    ceres::Solver::Summary summary;
    ceres::Solve(so, &cp, &summary);
    c.iterations = static_cast<int>(summary.iterations.size()) - 1;
    c_->corrector_iterations += std::max(0, c.iterations);
    if (pinned != nullptr) c.u(n_) = w_ * *pinned;
    if (!EvalF(c.u, pinned, &c.f)) {
      c.why = "the residual cannot be evaluated at " + Where(c.u, pinned) + " (Ceres: " +
              summary.message + ")";
      return c;
    }
    c.residual = c.f.lpNorm<Eigen::Infinity>();
    c.ok = c.residual <= o_.residual_tolerance;
    if (!c.ok) {
      c.why = "no convergence in " + std::to_string(c.iterations) + " Ceres iterations (max |F| = " +
              NumberForMessage(c.residual) + ", " + summary.message + ") at " + Where(c.u, pinned);
    }
    return c;
  }

  // A branch point at the corrected u: Jacobian, tangent oriented along `orient`, multipliers,
  // described data. False (with *why) if the Jacobian has no unique null vector.
  bool MakePoint(const Correction& c, const double* pinned, const VectorXd& orient, BranchPoint* p,
                 MatrixXd* jac, std::string* why) {
    if (!EvalJ(c.u, pinned, c.f, jac)) {
      *why = "the Jacobian cannot be evaluated at " + Where(c.u, pinned);
      return false;
    }
    VectorXd t;
    if (!Tangent(*jac, orient, &t)) {
      *why = "the Jacobian [F_x, F_lambda] is rank deficient at " + Where(c.u, pinned) +
             " (branch point or singular problem)";
      return false;
    }
    p->parameter = pinned != nullptr ? *pinned : Lambda(c.u);
    p->x = c.u.head(n_);
    p->tangent = t;
    p->corrector_iterations = c.iterations;
    p->residual_norm = c.residual;
    MatrixXd unscaled = *jac;
    unscaled.col(n_) *= w_;
    Eigen::VectorXcd mu;
    p->has_multipliers = problem_.Multipliers(p->x, p->parameter, unscaled, &mu) == EvalStatus::kOk &&
                         mu.allFinite();
    if (p->has_multipliers) {
      std::sort(mu.data(), mu.data() + mu.size(),
                [](const std::complex<double>& l, const std::complex<double>& r) {
                  if (std::abs(l) != std::abs(r)) return std::abs(l) > std::abs(r);
                  return l.imag() > r.imag();
                });
      p->multipliers = mu;
      p->stable = mu.size() == 0 || mu.cwiseAbs().maxCoeff() < 1;
    } else {
      p->multipliers.resize(0);
      p->stable = false;
    }
    if (problem_.Describe(p->x, p->parameter, &p->data) != EvalStatus::kOk) {
      p->data.state = p->x;
      p->data.outputs.setConstant(num_outputs_, std::numeric_limits<double>::quiet_NaN());
    }
    return true;
  }

  TestValues Tests(const BranchPoint& p) const {
    TestValues v;
    v.fold = p.tangent(n_);
    v.has_mu = p.has_multipliers && p.multipliers.size() > 0;
    if (!v.has_mu) return v;
    std::complex<double> pd = 1, ns = 1;
    const Eigen::VectorXcd& mu = p.multipliers;
    for (Eigen::Index i = 0; i < mu.size(); ++i) {
      pd *= 1.0 + mu(i);
      for (Eigen::Index j = i + 1; j < mu.size(); ++j) ns *= mu(i) * mu(j) - 1.0;
      const bool is_complex = std::abs(mu(i).imag()) > o_.complex_tolerance;
      if (!is_complex && mu(i).real() < -1) ++v.real_below_minus_one;
      if (is_complex && std::abs(mu(i)) > 1) ++v.complex_outside;
    }
    v.pd = pd.real();
    v.ns = ns.real();
    return v;
  }

  std::string Where(const VectorXd& u, const double* pinned) const {
    return problem_.ParameterName() + " = " + NumberForMessage(pinned != nullptr ? *pinned : Lambda(u));
  }

  const ContinuationOptions& options() const { return o_; }
  ContinuationProblem& problem() { return problem_; }
  ContinuationCounters* counters() { return c_; }

 private:
  ContinuationProblem& problem_;
  const ContinuationOptions& o_;
  ContinuationCounters* c_;
  int n_;
  Eigen::Index num_outputs_;
  double w_;
};

double TestValue(BifurcationType type, const TestValues& v) {
  switch (type) {
    case BifurcationType::kFold: return v.fold;
    case BifurcationType::kPeriodDoubling: return v.pd;
    case BifurcationType::kNeimarkSacker: return v.ns;
  }
  return 0;
}

// Follows a branch whose last point is already in result->branch (with its tangent).
class Tracer {
 public:
  Tracer(Engine* engine, ContinuationResult* result, const ContinuationCallback& callback)
      : e_(*engine), r_(*result), o_(engine->options()), callback_(callback) {}

  void Run(double ds, MatrixXd last_jacobian, long points_done) {
    const int n = e_.n();
    std::vector<BranchPoint>& pts = r_.branch.points;
    long points = points_done;
    std::string last_failure;
    while (true) {
      if (points >= o_.max_points) {
        Finish(ContinuationStatus::kMaxPoints,
               "stopped after max_points = " + std::to_string(o_.max_points) + " points at " +
                   r_.branch.parameter + " = " + NumberForMessage(pts.back().parameter) + " before the target " +
                   NumberForMessage(o_.target));
        return;
      }
      const BranchPoint& pk = pts.back();
      const VectorXd uk = e_.Scaled(pk.x, pk.parameter);
      const VectorXd& tk = pk.tangent;
      Correction c = e_.Correct(uk + ds * tk, tk, tk.dot(uk) + ds, nullptr, &last_jacobian);
      BranchPoint p;
      MatrixXd jac;
      std::string why = c.why;
      bool ok = c.ok && e_.MakePoint(c, nullptr, tk, &p, &jac, &why);
      if (ok) {
        const double angle = std::acos(std::clamp(p.tangent.dot(tk), -1.0, 1.0));
        if (angle > o_.max_tangent_angle) {
          ok = false;
          why = "the tangent turned by " + NumberForMessage(angle) + " rad > max_tangent_angle " +
                NumberForMessage(o_.max_tangent_angle) + " at " + r_.branch.parameter + " = " +
                NumberForMessage(p.parameter);
        }
      }
      double s = ds;
      bool landed = false;
      if (ok && (pk.parameter - o_.target) * (p.parameter - o_.target) <= 0) {
        // The step crossed the target: land on it exactly, lambda fixed, from the interpolated x.
        const double f = (o_.target - pk.parameter) / (p.parameter - pk.parameter);
        VectorXd guess = uk + f * (e_.Scaled(p.x, p.parameter) - uk);
        const double target = o_.target;
        guess(n) = e_.w() * target;
        VectorXd en = VectorXd::Zero(n + 1);
        en(n) = 1;
        Correction cl = e_.Correct(guess, en, e_.w() * target, &target, nullptr);
        BranchPoint pl;
        MatrixXd jl;
        std::string whyl = cl.why;
        if (cl.ok && e_.MakePoint(cl, &target, tk, &pl, &jl, &whyl)) {
          p = pl;
          jac = jl;
          s = tk.dot(e_.Scaled(p.x, p.parameter) - uk);
          landed = true;
        } else {
          ok = false;
          why = "landing on the target failed: " + whyl;
        }
      }
      if (!ok) {
        ++r_.counters.steps_rejected;
        if (ds <= o_.min_step * (1 + 1e-12)) {
          Finish(ContinuationStatus::kLostBranch,
                 "lost the branch after " + r_.branch.parameter + " = " + NumberForMessage(pk.parameter) +
                     ": no step down to min_step = " + NumberForMessage(o_.min_step) + " converged; last: " +
                     why);
          return;
        }
        ds = std::max(ds * o_.step_shrink, o_.min_step);
        continue;
      }
      p.step = s;
      p.arclength = pk.arclength + s;
      if (o_.detect_bifurcations) Detect(static_cast<int>(pts.size()) - 1, p, s);
      pts.push_back(std::move(p));
      ++points;
      ++r_.counters.points;
      if (landed) {
        Finish(ContinuationStatus::kReachedEnd,
               "reached " + r_.branch.parameter + " = " + NumberForMessage(o_.target) + " after " +
                   std::to_string(pts.size()) + " points");
        return;
      }
      if (callback_ && !callback_(r_.branch)) {
        Finish(ContinuationStatus::kStopped,
               "stopped by the callback at " + r_.branch.parameter + " = " +
                   NumberForMessage(pts.back().parameter));
        return;
      }
      if (c.iterations <= o_.easy_iterations) ds = std::min(ds * o_.step_growth, o_.max_step);
      last_jacobian = jac;
    }
  }

  void Finish(ContinuationStatus status, std::string message) {
    r_.status = status;
    r_.message = std::move(message);
    if (callback_ && status == ContinuationStatus::kReachedEnd) callback_(r_.branch);
  }

 private:
  // Detects bifurcations between point k (in the branch) and the new point p at arclength s1
  // from it, and locates each.
  void Detect(int k, const BranchPoint& p, double s1) {
    const BranchPoint& pk = r_.branch.points[static_cast<size_t>(k)];
    const TestValues a = e_.Tests(pk), b = e_.Tests(p);
    if (a.fold * b.fold < 0) Locate(BifurcationType::kFold, k, p, s1);
    if (a.has_mu && b.has_mu) {
      if (a.pd * b.pd < 0 || a.real_below_minus_one != b.real_below_minus_one) {
        Locate(BifurcationType::kPeriodDoubling, k, p, s1);
      }
      if (a.ns * b.ns < 0 && a.complex_outside != b.complex_outside) {
        Locate(BifurcationType::kNeimarkSacker, k, p, s1);
      }
    }
  }

  // The corrected point at arclength s from point k (along its tangent), for s in (0, s1).
  bool PointAt(int k, const BranchPoint& p1, double s1, double s, BranchPoint* q) {
    const BranchPoint& pk = r_.branch.points[static_cast<size_t>(k)];
    const VectorXd uk = e_.Scaled(pk.x, pk.parameter);
    const VectorXd u1 = e_.Scaled(p1.x, p1.parameter);
    const VectorXd& tk = pk.tangent;
    ++r_.counters.location_corrections;
    Correction c = e_.Correct(uk + (s / s1) * (u1 - uk), tk, tk.dot(uk) + s, nullptr, nullptr);
    MatrixXd jac;
    std::string why;
    return c.ok && e_.MakePoint(c, nullptr, tk, q, &jac, &why);
  }

  // Safeguarded secant (Illinois variant of regula falsi, Dowell & Jarratt 1971) on the test
  // function in the arclength s from point k; falls back to bisection when the secant stalls.
  void Locate(BifurcationType type, int k, const BranchPoint& p1, double s1) {
    const BranchPoint& pk = r_.branch.points[static_cast<size_t>(k)];
    double sa = 0, sb = s1;
    double fa = TestValue(type, e_.Tests(pk)), fb = TestValue(type, e_.Tests(p1));
    BranchPoint qa = pk, qb = p1;
    Bifurcation bif;
    bif.type = type;
    bool located = fa * fb < 0;
    int side = 0;
    double last_width = sb - sa;
    for (int it = 0; located && it < o_.max_location_iterations &&
                     sb - sa > o_.bifurcation_tolerance;
         ++it) {
      double sc = (fa * sb - fb * sa) / (fa - fb);
      // Every third iteration without halving the bracket, or a secant point at an end: bisect.
      const double width = sb - sa;
      if (!(sc > sa + 1e-3 * width && sc < sb - 1e-3 * width) ||
          (it % 3 == 2 && width > 0.5 * last_width)) {
        sc = 0.5 * (sa + sb);
      }
      if (it % 3 == 2) last_width = width;
      BranchPoint qc;
      if (!PointAt(k, p1, s1, sc, &qc)) {
        sc = 0.5 * (sa + sb);
        if (!PointAt(k, p1, s1, sc, &qc)) {
          located = false;
          break;
        }
      }
      const double fc = TestValue(type, e_.Tests(qc));
      if (fc == 0) {
        sa = sb = sc;
        qa = qb = qc;
        fa = fb = 0;
        break;
      }
      if (fc * fb > 0) {
        sb = sc;
        fb = fc;
        qb = std::move(qc);
        if (side == -1) fa *= 0.5;
        side = -1;
      } else {
        sa = sc;
        fa = fc;
        qa = std::move(qc);
        if (side == +1) fb *= 0.5;
        side = +1;
      }
    }
    if (located && sb - sa > o_.bifurcation_tolerance && fa != 0) located = false;
    const BranchPoint& best = std::abs(fa) <= std::abs(fb) ? qa : qb;
    const double sbest = std::abs(fa) <= std::abs(fb) ? sa : sb;
    if (located) {
      bif.parameter = best.parameter;
      bif.x = best.x;
      bif.data = best.data;
      bif.multipliers = best.multipliers;
      bif.arclength = pk.arclength + sbest;
    } else {
      // Detected only: linear interpolation of the test function between the points.
      // (Clamped: with two real multipliers crossing -1 in one step the test values need not
      // change sign.)
      const double f = fa / (fa - fb);
      const double sc = std::isfinite(f) && f >= 0 && f <= 1 ? sa + f * (sb - sa) : 0.5 * (sa + sb);
      bif.parameter = qa.parameter + (sc - sa) / (sb - sa) * (qb.parameter - qa.parameter);
      const double g = (sc - sa) / (sb - sa);
      bif.x = qa.x + g * (qb.x - qa.x);
      bif.data.state = qa.data.state + g * (qb.data.state - qa.data.state);
      bif.data.outputs = qa.data.outputs + g * (qb.data.outputs - qa.data.outputs);
      bif.multipliers = best.multipliers;
      bif.arclength = pk.arclength + sc;
    }
    bif.parameter_low = std::min(qa.parameter, qb.parameter);
    bif.parameter_high = std::max(qa.parameter, qb.parameter);
    bif.located = located;
    bif.index = (bif.arclength - pk.arclength) <= 0.5 * s1 ? k : k + 1;
    r_.branch.bifurcations.push_back(std::move(bif));
  }

  Engine& e_;
  ContinuationResult& r_;
  const ContinuationOptions& o_;
  const ContinuationCallback& callback_;
};

void CheckOptions(const ContinuationOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw InvalidArgument(why);
}

void NameBranch(ContinuationProblem& problem, const ContinuationOptions& options, Branch* b) {
  b->parameter = problem.ParameterName();
  b->unknown_names = problem.UnknownNames();
  b->state_names = problem.StateNames();
  b->output_names = problem.OutputNames();
  b->parameter_weight = options.parameter_weight;
}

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

}  // namespace

ContinuationResult Continue(ContinuationProblem& problem, const Eigen::VectorXd& x0, double lambda0,
                            const ContinuationOptions& options,
                            const ContinuationCallback& callback) {
  CheckOptions(options);
  const int n = problem.dimension();
  Require(n >= 1, "Continue: problem dimension is " + std::to_string(n) + "; it must be >= 1");
  Require(x0.size() == n, "Continue: x0 has " + std::to_string(x0.size()) +
                              " entries but the problem has " + std::to_string(n) +
                              " unknowns (" + JoinNames(problem.UnknownNames()) + ")");
  Require(x0.allFinite(), "Continue: x0 is not finite");
  Require(std::isfinite(lambda0), "Continue: the start value of " + problem.ParameterName() +
                                      " is not finite");
  Require(lambda0 != options.target,
          "Continue: the start value of " + problem.ParameterName() + " equals the target " +
              NumberForMessage(options.target) + "; set options.target to another value");

  ContinuationResult r;
  r.options = options;
  NameBranch(problem, options, &r.branch);
  const long strides0 = problem.strides();
  Engine e(problem, r.options, &r.counters);
  Tracer tracer(&e, &r, callback);

  const double lambda = lambda0;
  VectorXd en = VectorXd::Zero(n + 1);
  en(n) = 1;
  Correction c = e.Correct(e.Scaled(x0, lambda0), en, e.w() * lambda0, &lambda, nullptr);
  BranchPoint p0;
  MatrixXd jac;
  std::string why = c.why;
  const int dir = options.initial_direction != 0 ? options.initial_direction
                                                 : (options.target > lambda0 ? 1 : -1);
  if (c.ok && e.MakePoint(c, &lambda, dir * en, &p0, &jac, &why)) {
    r.branch.points.push_back(std::move(p0));
    r.counters.points = 1;
    if (callback && !callback(r.branch)) {
      tracer.Finish(ContinuationStatus::kStopped, "stopped by the callback at the start point");
    } else {
      tracer.Run(options.initial_step, jac, 1);
    }
  } else {
    r.status = ContinuationStatus::kNoStartPoint;
    r.message = "no solution at the start " + problem.ParameterName() + " = " + NumberForMessage(lambda0) +
                ": " + why;
  }
  if (strides0 >= 0) r.counters.strides = problem.strides() - strides0;
  return r;
}

ContinuationResult Resume(ContinuationProblem& problem, const Branch& saved,
                          const ContinuationOptions& options,
                          const ContinuationCallback& callback) {
  CheckOptions(options);
  const int n = problem.dimension();
  Require(saved.points.size() >= 2, "Resume: the saved branch has " +
                                        std::to_string(saved.points.size()) +
                                        " points; at least two are needed to continue");
  Require(saved.parameter == problem.ParameterName(),
          "Resume: the saved branch continues '" + saved.parameter + "' but the problem's parameter is '" +
              problem.ParameterName() + "'");
  Require(saved.unknown_names == problem.UnknownNames(),
          "Resume: the saved branch's unknowns (" + JoinNames(saved.unknown_names) +
              ") differ from the problem's (" + JoinNames(problem.UnknownNames()) + ")");
  for (const BranchPoint& p : saved.points) {
    Require(p.x.size() == n && p.x.allFinite() && std::isfinite(p.parameter),
            "Resume: a saved point has " + std::to_string(p.x.size()) +
                " unknowns or non-finite values; expected " + std::to_string(n) + " finite values");
  }

  ContinuationResult r;
  r.options = options;
  NameBranch(problem, options, &r.branch);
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
  const long strides0 = problem.strides();
  Engine e(problem, r.options, &r.counters);
  Tracer tracer(&e, &r, callback);

  BranchPoint& last = r.branch.points.back();
  const BranchPoint& prev = r.branch.points[r.branch.points.size() - 2];
  if (last.parameter == options.target) {
    r.status = ContinuationStatus::kReachedEnd;
    r.message = "the saved branch already ends at the target " + problem.ParameterName() + " = " +
                NumberForMessage(options.target);
    return r;
  }
  // Re-correct the last point (the problem's settings may differ from the saving run's) and take
  // its tangent along the secant from the point before it.
  const VectorXd ul = e.Scaled(last.x, last.parameter);
  const VectorXd secant = ul - e.Scaled(prev.x, prev.parameter);
  const double lambda = last.parameter;
  VectorXd en = VectorXd::Zero(n + 1);
  en(n) = 1;
  Correction c = e.Correct(ul, en, e.w() * lambda, &lambda, nullptr);
  BranchPoint fresh;
  MatrixXd jac;
  std::string why = c.why;
  if (!(c.ok && e.MakePoint(c, &lambda, secant, &fresh, &jac, &why))) {
    r.status = ContinuationStatus::kNoStartPoint;
    r.message = "cannot resume: the last saved point (" + problem.ParameterName() + " = " +
                NumberForMessage(lambda) + ") does not correct: " + why;
  } else {
    fresh.arclength = last.arclength;
    fresh.step = last.step;
    last = std::move(fresh);
    const double ds = std::clamp(secant.norm(), options.min_step, options.max_step);
    tracer.Run(ds, jac, 0);
  }
  if (strides0 >= 0) r.counters.strides = problem.strides() - strides0;
  return r;
}

}  // namespace hybridgait
