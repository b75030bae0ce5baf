#include "hybridgait/optimize/optimize.h"

#include <algorithm>
#include <cmath>
#include <atomic>
#include <memory>
#include <mutex>
#include <random>
#include <thread>

#include <Eigen/QR>
#include <nlopt.h>

#include "hybridgait/core/errors.h"
#include "hybridgait/core/interrupt.h"
#include "hybridgait/core/option_schema.h"
#include "hybridgait/optimize/box_bfgs.h"
#include "hybridgait/optimize/stability.h"
#include "hybridgait/poincare/stride_jacobian.h"

namespace hybridgait {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// Relative step of the central differences of an event crossing's rate (CrossingRateGradient):
// the strides' error (rtol 1e-10) over it stays below 1e-5 of the rate's scale.
constexpr double kRateStep = 1e-5;
// The relative fall of the objective that counts as an improvement: above the noise of the
// re-checked gait's objective (its cycle is good to the residual tolerance, 1e-10).
constexpr double kImprovement = 1e-8;
// Gradient algorithms with the inner solve also stop when the objective changes by less than
// this (relative): the objective is good to ~1e-10, so the parameters' tolerance alone is never
// met at an optimum on a bound or in a flat valley.
constexpr double kGradientFtol = 1e-9;
// Most Ceres iterations of a gradient algorithm's inner search (OptimizeOptions::cycle's
// max_iterations if lower).
constexpr int kTrialIterations = 8;
// The least distance (max norm of the free states) between a predicted and a found cycle that
// counts as a jump to another family of gaits (Run::Jumped).
constexpr double kJumpFloor = 1e-2;
// The relative excess of the final stability measure over max_multiplier still accepted: the
// measure of the re-checked gait differs from the optimizer's by the cycle's own error.
constexpr double kBoundTolerance = 1e-6;

// The stability measure of a cycle whose exact multipliers were computed (NaN otherwise).
double StabilityMeasure(const CycleResult& c) {
  if (!c.floquet_computed || !c.floquet.ok()) return kNaN;
  return SpectralRadiusBound(c.floquet.monodromy);
}

struct ResultText {
  nlopt_result code;
  const char* name;
  const char* meaning;
};
constexpr ResultText kResults[] = {
    {NLOPT_SUCCESS, "SUCCESS", "success"},
    {NLOPT_STOPVAL_REACHED, "STOPVAL_REACHED", "the objective reached the stop value"},
    {NLOPT_FTOL_REACHED, "FTOL_REACHED", "the objective changed less than its tolerance"},
    {NLOPT_XTOL_REACHED, "XTOL_REACHED",
     "the parameters changed less than the relative tolerance"},
    {NLOPT_MAXEVAL_REACHED, "MAXEVAL_REACHED", "the evaluation budget (max_evals) was used up"},
    {NLOPT_MAXTIME_REACHED, "MAXTIME_REACHED", "the time limit was reached"},
    {NLOPT_FAILURE, "FAILURE", "generic failure of the algorithm"},
    {NLOPT_INVALID_ARGS, "INVALID_ARGS", "invalid arguments (bounds or tolerances)"},
    {NLOPT_OUT_OF_MEMORY, "OUT_OF_MEMORY", "out of memory"},
    {NLOPT_ROUNDOFF_LIMITED, "ROUNDOFF_LIMITED",
     "halted by roundoff errors, near the best attainable point"},
    {NLOPT_FORCED_STOP, "FORCED_STOP", "stopped by an internal error of an evaluation"},
};
const ResultText& Describe(nlopt_result r) {
  static constexpr ResultText kUnknown{NLOPT_FAILURE, "UNKNOWN", "unknown result"};
  for (const ResultText& t : kResults) {
    if (t.code == r) return t;
  }
  return kUnknown;
}

nlopt_algorithm ToNlopt(OptimizeAlgorithm a) {
  switch (a) {
    case OptimizeAlgorithm::kBobyqa:
      return NLOPT_LN_BOBYQA;
    case OptimizeAlgorithm::kCobyla:
      return NLOPT_LN_COBYLA;
    case OptimizeAlgorithm::kNelderMead:
      return NLOPT_LN_NELDERMEAD;
    case OptimizeAlgorithm::kSbplx:
      return NLOPT_LN_SBPLX;
    case OptimizeAlgorithm::kSlsqp:
      return NLOPT_LD_SLSQP;
    case OptimizeAlgorithm::kAuglag:
      return NLOPT_AUGLAG_EQ;
    case OptimizeAlgorithm::kMma:
      return NLOPT_LD_MMA;
    case OptimizeAlgorithm::kCcsaq:
      return NLOPT_LD_CCSAQ;
    case OptimizeAlgorithm::kLbfgs:
    case OptimizeAlgorithm::kBfgs:  // not NLopt's (MinimizeBoxBfgs); never asked
      return NLOPT_LD_LBFGS;
  }
  return NLOPT_LN_BOBYQA;
}

// Owns an nlopt_opt.
struct Nlopt {
  explicit Nlopt(nlopt_algorithm a, unsigned n) : opt(nlopt_create(a, n)) {}
  ~Nlopt() { nlopt_destroy(opt); }
  Nlopt(const Nlopt&) = delete;
  Nlopt& operator=(const Nlopt&) = delete;
  nlopt_opt opt;
};

// The optimization in progress: scaling, evaluations, the best point.
//
// NLopt's variables: t, the varied parameters scaled to [0, 1] by their bounds (inner); or
// [u; t] with u the free states scaled to [0, 1] by their boxes (constraints). With constraints
// the objective is divided by |start objective| and constraint r by row_scale_[r].
class Run {
 public:
  Run(const HybridModel& model, const Eigen::VectorXd& z, const Eigen::VectorXd& p,
      const OptimizeOptions& o, const std::vector<int>& vary, const Eigen::VectorXd& lo,
      const Eigen::VectorXd& hi, const OptimizeCallback& progress)
      : model_(model), z_(z), p_(p), o_(o), vary_(vary), lo_(lo), hi_(hi), progress_(progress),
        objective_(o.objective == kMaxAbsMultiplierObjective ? -1
                                                              : model.OutputIndex(o.objective)) {}

  // The objective of a cycle: its output, or its stability measure.
  double ObjectiveOf(const CycleResult& c) const {
    return objective_ < 0 ? StabilityMeasure(c) : c.outputs[objective_];
  }
  // Whether a stability measure satisfies max_multiplier (always, without the bound).
  bool Feasible(double measure) const {
    return !o_.max_multiplier || measure <= *o_.max_multiplier * (1 + kBoundTolerance);
  }

  Eigen::VectorXd Parameters(const double* t) const {
    Eigen::VectorXd p = p_;
    for (size_t k = 0; k < vary_.size(); ++k) {
      p[vary_[k]] = lo_[static_cast<Eigen::Index>(k)] +
                    std::clamp(t[k], 0.0, 1.0) * (hi_[static_cast<Eigen::Index>(k)] -
                                                  lo_[static_cast<Eigen::Index>(k)]);
    }
    return p;
  }
  int num_varied() const { return static_cast<int>(vary_.size()); }
  int num_free() const { return static_cast<int>(map_->free_states().size()); }

  // ---- inner periodic solve: the value, and with `grad` its gradient along the cycles ----
  double InnerObjective(const double* t, double* grad) {
    const int k = num_varied();
    if (have_last_ && std::equal(t, t + k, last_t_.begin())) {
      // Asked again at the point just evaluated (SLSQP: the value, then the gradient): the cycle
      // is known, only its gradient is new; not a new evaluation.
      if (grad) {
        last_gradient_ok_ = last_ok_ && CycleGradient(last_state_, Parameters(t), grad);
        if (!last_gradient_ok_) std::fill(grad, grad + k, 0.0);
      }
      if (last_ok_ && last_state_ == warm_ && grad) AdoptTangent();
      return last_value_;
    }
    const Eigen::VectorXd p = Parameters(t);
    OptimizeProgress pr;
    pr.evaluation = ++evaluations_;
    double value = kNaN;
    try {
      model_.CheckParameters(p.data());
      const CycleResult c = inner_->Find(Predicted(t), z_, p);
      const double measure = o_.stability() ? StabilityMeasure(c) : 0;
      if (o_.min_event_rate && c.converged()) {
        last_crossing_ = SmallestCrossing(model_, c.events, p);
      }
      if (c.converged() && !Jumped(c.state) && std::isfinite(ObjectiveOf(c)) &&
          std::isfinite(measure) && CrossingAllowed() &&
          (grad == nullptr || CycleGradient(c.state, p, grad))) {
        value = ObjectiveOf(c);
        last_state_ = c.state;
        // The next search starts here, for the derivative-free algorithms; the gradient ones
        // from their iterate, the best point so far (a worse trial point is one their line
        // search or conservative step turns back from), the start gait being the first.
        if (!UsesGradients(o_.algorithm) || value < best_ || evaluations_ == 1) {
          previous_warm_ = warm_;
          warm_ = c.state;
          if (grad) AdoptTangent();
        }
        pr.violation = c.residual;
        if (o_.stability()) pr.stability = measure;
        last_measure_ = measure;
      }
    } catch (const InvalidArgument&) {
      // outside the model's domain: rejected like a point without a gait
    }
    if (std::isnan(value)) {
      ++rejected_;
      pr.rejected = true;
      // Worse than everything seen, so the algorithm moves away from here.
      value = Penalty();
      if (grad) std::fill(grad, grad + num_varied(), 0.0);
    } else if (Feasible(last_measure_)) {
      Record(value, p, last_state_);
    } else {
      worst_ = std::max(worst_, value);
    }
    pr.objective = pr.rejected ? kNaN : value;
    pr.best = best_;
    if (progress_) progress_(pr);
    last_t_.assign(t, t + k);
    have_last_ = true;
    last_ok_ = !pr.rejected;
    last_gradient_ok_ = grad != nullptr && last_ok_;
    last_value_ = value;
    return value;
  }
  // The scaled stability constraint (phi_16 - R) / R at t (inner solve, max_multiplier): from the
  // evaluation just made at t, else a new one; a point without a gait counts as infeasible.
  double InnerStabilityConstraint(const double* t) {
    const int k = num_varied();
    if (!(have_last_ && std::equal(t, t + k, last_t_.begin()))) InnerObjective(t, nullptr);
    if (!last_ok_) return 1;
    return (last_measure_ - *o_.max_multiplier) / *o_.max_multiplier;
  }
  // ---- the transversality constraint (min_event_rate, transversality.h) ----
  // Whether the last cycle's crossings are transversal enough to count as a gait: BFGS, which
  // takes no constraints, is told that a gait closer to grazing than min_event_rate has no value.
  bool CrossingAllowed() const {
    return !o_.min_event_rate || o_.algorithm != OptimizeAlgorithm::kBfgs ||
           last_crossing_.rate >= *o_.min_event_rate;
  }
  // (epsilon - rho_min) / epsilon at t, from the evaluation at t (made here if it was not), and
  // with `grad` its gradient along the cycles: d rho / d (x, p) of the least transversal crossing
  // by central differences of single strides, chained with the family's tangent dx/dp. A point
  // without a gait counts as infeasible (1, zero gradient).
  double InnerCrossingConstraint(const double* t, double* grad) {
    const int k = num_varied();
    if (!(have_last_ && std::equal(t, t + k, last_t_.begin())) || (grad && !last_gradient_ok_)) {
      scratch_.resize(k);
      InnerObjective(t, grad ? scratch_.data() : nullptr);
    }
    if (grad) std::fill(grad, grad + k, 0.0);
    if (!last_ok_ || last_crossing_.index < 0) return last_ok_ ? -1 : 1;
    const double eps = *o_.min_event_rate;
    if (grad && last_gradient_ok_ && new_tangent_y_ == last_state_) {
      Eigen::VectorXd dx, dp;
      std::string why;
      if (CrossingRateGradient(map_.get(), last_state_, z_, Parameters(t), last_crossing_,
                               map_->free_states(), vary_, kRateStep, &dx, &dp, &why)) {
        const Eigen::RowVectorXd g = dp.transpose() + dx.transpose() * new_tangent_;
        for (int j = 0; j < k; ++j) grad[j] = -g[j] * (hi_[j] - lo_[j]) / eps;
      }
    }
    return (eps - last_crossing_.rate) / eps;
  }
  // The constraint's value at t without counting or recording (the gradient check's stencil).
  bool InnerCrossingValue(const double* t, double* value) {
    const Eigen::VectorXd p = Parameters(t);
    const CycleResult c = inner_->Find(Predicted(t), z_, p);
    if (!c.converged() || Jumped(c.state)) return false;
    const EventCrossing e = SmallestCrossing(model_, c.events, p);
    if (e.index < 0) return false;
    *value = (*o_.min_event_rate - e.rate) / *o_.min_event_rate;
    return true;
  }
  const EventCrossing& last_crossing() const { return last_crossing_; }

  // Inner objective without counting or recording (the gradient check's stencil).
  bool InnerValue(const double* t, double* value) {
    const Eigen::VectorXd p = Parameters(t);
    const CycleResult c = inner_->Find(Predicted(t), z_, p);
    if (!c.converged() || Jumped(c.state) || !std::isfinite(c.outputs[objective_])) return false;
    *value = c.outputs[objective_];
    return true;
  }
  // d objective / d t along the cycles through (y, p): implicit differentiation of the
  // periodicity equations R(x, t) = 0, dx/dt = -(dR/dx)^+ dR/dt (least squares when there are
  // more periodic than free states), then the chain rule. One stride with its sensitivities.
  bool CycleGradient(const Eigen::VectorXd& y, const Eigen::VectorXd& p, double* grad) {
    jac_->ApplyAndCompute(y, z_, p, map_->free_states(), vary_, &stride_, &jres_);
    if (!jres_.ok) return false;
    const int nf = num_free(), k = num_varied();
    const std::vector<int>& per = map_->periodic_states();
    const int m = static_cast<int>(per.size());
    Eigen::MatrixXd dr(m, nf + k);
    for (int r = 0; r < m; ++r) {
      const int i = per[static_cast<size_t>(r)];
      dr.row(r) = jres_.dyend.row(i) - jres_.dystart.row(i);
    }
    Eigen::MatrixXd dxdt = -dr.leftCols(nf).colPivHouseholderQr().solve(dr.rightCols(k));
    Eigen::RowVectorXd g = jres_.doutputs.row(objective_).tail(k) +
                           jres_.doutputs.row(objective_).head(nf) * dxdt;
    for (int j = 0; j < k; ++j) grad[j] = g[j] * (hi_[j] - lo_[j]);
    if (!g.allFinite() || !dxdt.allFinite()) return false;
    // The tangent of the family of cycles at y (AdoptTangent makes it the predictor's).
    new_tangent_y_ = y;
    new_tangent_t_.resize(k);
    for (int j = 0; j < k; ++j) {
      new_tangent_t_[j] = (p[vary_[static_cast<size_t>(j)]] - lo_[j]) / (hi_[j] - lo_[j]);
    }
    new_tangent_ = dxdt;
    return true;
  }
  // The tangent of the last gradient computed, for the searches that start from its cycle.
  void AdoptTangent() {
    tangent_y_ = new_tangent_y_;
    tangent_t_ = new_tangent_t_;
    tangent_ = new_tangent_;
  }
  // The first guess of the cycle at t: the last cycle found, moved along the family's tangent
  // when it is known there (gradient algorithms): y + dx/dt (t - t_y), so that the search starts
  // within the first-order error of the step and needs a few Newton steps only.
  // A long step can carry the linear prediction far off (or off the model's domain), so of the
  // two guesses, the last cycle and the predicted one, the search starts from the one whose stride
  // misses periodicity least (one plain stride each, against the Jacobians of the search).
  Eigen::VectorXd Predicted(const double* t) {
    predicted_.resize(0);
    if (tangent_.size() == 0 || tangent_y_ != warm_) return warm_;
    const int k = num_varied();
    Eigen::VectorXd dt(k);
    // dt in the parameters' own units: the tangent is d x / d p.
    for (int j = 0; j < k; ++j) {
      dt[j] = (std::clamp(t[j], 0.0, 1.0) - tangent_t_[j]) * (hi_[j] - lo_[j]);
    }
    const Eigen::VectorXd dx = tangent_ * dt;
    Eigen::VectorXd y = warm_;
    for (int i = 0; i < num_free(); ++i) y[map_->free_states()[static_cast<size_t>(i)]] += dx[i];
    predicted_ = y;
    predicted_step_ = dx.lpNorm<Eigen::Infinity>();
    const Eigen::VectorXd p = Parameters(t);
    const double from_warm = GuessResidual(warm_, p);
    const double from_predicted = GuessResidual(y, p);
    return from_predicted < from_warm ? y : warm_;
  }
  // Whether the cycle y found from the last prediction lies on another family of gaits: its free
  // states further from the predicted ones than the prediction moved them (and than 0.01). Along
  // one family the prediction's error is of second order in the step; a search that converges
  // further away has jumped to another gait, where the objective is discontinuous and the
  // gradient algorithm's model meaningless, so the point counts as rejected.
  bool Jumped(const Eigen::VectorXd& y) const {
    if (predicted_.size() == 0) return false;
    double off = 0;
    for (int i : map_->free_states()) off = std::max(off, std::abs(y[i] - predicted_[i]));
    return off > std::max(predicted_step_, kJumpFloor);
  }
  // The largest periodicity residual of the stride from y at p (infinite where it fails).
  double GuessResidual(const Eigen::VectorXd& y, const Eigen::VectorXd& p) {
    try {
      map_->Apply(y, z_, p, &guess_stride_);
    } catch (const InvalidArgument&) {
      return kInf;
    }
    if (!guess_stride_.ok()) return kInf;
    double worst = 0;
    for (int i : map_->periodic_states()) {
      worst = std::max(worst, std::abs(guess_stride_.y_end[i] - guess_stride_.y_start[i]));
    }
    return worst;
  }

  // ---- periodicity as constraints: v = [scaled free states u; scaled varied parameters t] ----
  // Evaluates the stride (and its Jacobian when asked) at v, cached by value.
  bool Stride(const double* v, bool jacobian, bool count = true) {
    const int nf = num_free();
    const int n = nf + num_varied();
    Eigen::Map<const Eigen::VectorXd> vv(v, n);
    if (have_ && vv == v_ && (!jacobian || have_jac_)) return stride_ok_;
    const bool fresh = !(have_ && vv == v_);
    if (fresh) {
      v_ = vv;
      have_ = true;
      have_jac_ = false;
      y_in_ = States(v);
      p_eval_ = Parameters(v + nf);
    }
    if (fresh) {
      stride_ok_ = false;
      try {
        model_.CheckParameters(p_eval_.data());
        if (jacobian) {
          jac_->ApplyAndCompute(y_in_, z_, p_eval_, map_->free_states(), vary_, &stride_, &jres_);
          have_jac_ = jres_.ok;
          stride_ok_ = jres_.ok;
        } else {
          map_->Apply(y_in_, z_, p_eval_, &stride_);
          stride_ok_ = stride_.ok();
        }
        stride_ok_ = stride_ok_ && std::isfinite(stride_.outputs[objective_]);
      } catch (const InvalidArgument&) {
      }
    } else if (jacobian && stride_ok_) {
      // The stride is known; only its derivatives are new.
      jac_->Compute(y_in_, z_, p_eval_, stride_, map_->free_states(), vary_, &jres_);
      have_jac_ = jres_.ok;
      stride_ok_ = jres_.ok;
    }
    if (fresh && count) {
      ++evaluations_;
      OptimizeProgress pr;
      pr.evaluation = evaluations_;
      if (stride_ok_) {
        pr.objective = stride_.outputs[objective_];
        pr.violation = Violation();
        if (pr.violation <= o_.periodicity_tolerance * 10) Record(pr.objective, p_eval_, y_in_);
      } else {
        pr.rejected = true;
        ++rejected_;
      }
      pr.best = best_;
      if (progress_) progress_(pr);
    }
    return stride_ok_;
  }
  Eigen::VectorXd States(const double* u) const {
    Eigen::VectorXd y = y_base_;
    const int nf = num_free();
    for (int i = 0; i < nf; ++i) {
      y[map_->free_states()[static_cast<size_t>(i)]] = xl_[i] + u[i] * (xu_[i] - xl_[i]);
    }
    return y;
  }
  double Violation() const {
    double worst = 0;
    for (int i : map_->periodic_states()) {
      worst = std::max(worst, std::abs(stride_.y_end[i] - stride_.y_start[i]));
    }
    return worst;
  }
  double ConstrainedObjective(const double* v, double* grad) {
    const int n = num_free() + num_varied();
    if (!Stride(v, grad != nullptr)) {
      if (grad) std::fill(grad, grad + n, 0.0);
      return Penalty() / objective_scale_;
    }
    if (grad) {
      for (int c = 0; c < n; ++c) grad[c] = jres_.doutputs(objective_, c) * Scale(c) / objective_scale_;
    }
    return stride_.outputs[objective_] / objective_scale_;
  }
  void Constraints(unsigned m, double* result, const double* v, double* grad) {
    const int n = num_free() + num_varied();
    if (!Stride(v, grad != nullptr)) {
      std::fill(result, result + m, 1e3);
      if (grad) std::fill(grad, grad + static_cast<size_t>(m) * static_cast<size_t>(n), 0.0);
      return;
    }
    ConstraintValues(result, grad);
  }
  // The scaled constraints (and their Jacobian, row-major m x n) of the current stride.
  void ConstraintValues(double* result, double* grad) const {
    const int n = num_free() + num_varied();
    const std::vector<int>& per = map_->periodic_states();
    for (size_t r = 0; r < per.size(); ++r) {
      const int i = per[r];
      const double w = row_scale_[static_cast<Eigen::Index>(r)];
      result[r] = (stride_.y_end[i] - stride_.y_start[i]) / w;
      if (grad) {
        for (int c = 0; c < n; ++c) {
          grad[r * static_cast<size_t>(n) + static_cast<size_t>(c)] =
              (jres_.dyend(i, c) - jres_.dystart(i, c)) * Scale(c) / w;
        }
      }
    }
  }
  // d (unscaled variable) / d (scaled variable) of column c.
  double Scale(int c) const {
    const int nf = num_free();
    return c < nf ? xu_[c] - xl_[c] : hi_[c - nf] - lo_[c - nf];
  }

  void SetInner(const CycleOptions& co, const Eigen::VectorXd& warm, bool gradients) {
    inner_ = std::make_unique<CycleFinder>(model_, co);
    warm_ = warm;
    if (gradients) MakeJacobian(co);
  }
  // The constraint formulation from the start cycle y: variables' boxes, the scaling of the
  // objective and of each constraint (the norm of its scaled gradient row at the start).
  // Returns false (with *why) if the start stride or its derivatives fail.
  bool SetConstrained(const CycleOptions& co, const Eigen::VectorXd& y, double start_objective,
                      std::vector<double>* v0, std::string* why) {
    MakeJacobian(co);
    y_base_ = y;
    const int nf = num_free(), k = num_varied();
    xl_.resize(nf);
    xu_.resize(nf);
    v0->clear();
    for (int i = 0; i < nf; ++i) {
      const double x = y[map_->free_states()[static_cast<size_t>(i)]];
      const double d = std::max(0.2, 0.5 * std::abs(x));
      xl_[i] = x - d;
      xu_[i] = x + d;
      v0->push_back(0.5);
    }
    objective_scale_ = std::max(std::abs(start_objective), 1e-12);
    const size_t m = map_->periodic_states().size();
    row_scale_ = Eigen::VectorXd::Ones(static_cast<Eigen::Index>(m));
    const bool ok = StartRowScales(v0, why);
    have_ = false;  // NLopt's first evaluation at the start counts as one
    return ok && k > 0;
  }
  const StrideMap& map() const { return *map_; }

  void Record(double value, const Eigen::VectorXd& p, const Eigen::VectorXd& state) {
    worst_ = std::max(worst_, value);
    if (value < best_) {
      best_ = value;
      best_p_ = p;
      best_state_ = state;
    }
  }
  // The start gait: the first worst value, and the first best if it is feasible.
  void Seed(double value, double measure, const Eigen::VectorXd& p, const Eigen::VectorXd& state) {
    worst_ = value;
    if (Feasible(measure)) Record(value, p, state);
  }
  bool have_best() const { return best_p_.size() > 0; }
  double Penalty() const { return worst_ + std::max(1.0, std::abs(worst_)); }

  // The cycle of the last gradient computed (empty before the first).
  const Eigen::VectorXd& gradient_state() const { return new_tangent_y_; }
  // Searches start again from the cycle they started from before the last evaluation moved
  // them (BFGS: a lower point whose gradient failed is not its iterate).
  void RevertWarm() {
    if (previous_warm_.size() > 0) warm_ = previous_warm_;
  }
  // Whether the last point evaluated had a gait, and (when asked) a gradient.
  bool last_ok() const { return last_ok_; }
  bool last_gradient_ok() const { return last_gradient_ok_; }
  int evaluations() const { return evaluations_; }
  int rejected() const { return rejected_; }
  double best() const { return best_; }
  const Eigen::VectorXd& best_parameters() const { return best_p_; }
  const Eigen::VectorXd& best_state() const { return best_state_; }
  const Eigen::VectorXd& xl() const { return xl_; }
  const Eigen::VectorXd& xu() const { return xu_; }
  const Eigen::VectorXd& row_scale() const { return row_scale_; }

  // Where the stride at v (constraint formulation) or the inner objective at t failed, if so.
  const StrideResult& last_stride() const { return stride_; }
  const StrideJacobianResult& last_jacobian() const { return jres_; }

 private:
  void MakeJacobian(const CycleOptions& co) {
    map_ = std::make_unique<StrideMap>(model_, co.stride_map);
    jac_ = std::make_unique<StrideJacobian>(*map_, /*exact=*/true, co.jacobian_relative_step);
  }
  // The start point's constraint rows, for their scales: each row's norm in the scaled variables,
  // floored at 1e-6 of the largest so an (almost) empty row is not blown up.
  bool StartRowScales(std::vector<double>* v0, std::string* why) {
    const int nf = num_free(), k = num_varied();
    std::vector<double> v(*v0);
    for (int j = 0; j < k; ++j) v.push_back(t0_[static_cast<size_t>(j)]);
    if (!Stride(v.data(), true, /*count=*/false)) {
      *why = jres_.message.empty() ? stride_.message : jres_.message;
      return false;
    }
    const std::vector<int>& per = map_->periodic_states();
    const int n = nf + k;
    Eigen::VectorXd norms(static_cast<Eigen::Index>(per.size()));
    for (size_t r = 0; r < per.size(); ++r) {
      const int i = per[r];
      double sum = 0;
      for (int c = 0; c < n; ++c) {
        const double d = (jres_.dyend(i, c) - jres_.dystart(i, c)) * Scale(c);
        sum += d * d;
      }
      norms[static_cast<Eigen::Index>(r)] = std::sqrt(sum);
    }
    const double top = norms.maxCoeff();
    if (!(top > 0) || !std::isfinite(top)) {
      *why = "the periodicity constraints have no gradient at the start";
      return false;
    }
    row_scale_ = norms.cwiseMax(1e-6 * top);
    *v0 = v;
    return true;
  }

 public:
  std::vector<double> t0_;  // the scaled start parameters (set before SetConstrained)

 private:
  const HybridModel& model_;
  Eigen::VectorXd z_, p_;
  const OptimizeOptions& o_;
  std::vector<int> vary_;
  Eigen::VectorXd lo_, hi_;
  const OptimizeCallback& progress_;
  int objective_;
  int evaluations_ = 0, rejected_ = 0;
  double best_ = kInf, worst_ = -kInf;
  Eigen::VectorXd best_p_, best_state_;
  // inner solve
  std::unique_ptr<CycleFinder> inner_;
  Eigen::VectorXd warm_, previous_warm_;
  // The family's tangent dx_free/dt at the cycle tangent_y_ (scaled parameters tangent_t_).
  Eigen::MatrixXd tangent_, new_tangent_;
  Eigen::VectorXd tangent_y_, tangent_t_, new_tangent_y_, new_tangent_t_;
  Eigen::VectorXd last_state_;  // the cycle of the last point evaluated (when it had one)
  Eigen::VectorXd predicted_;   // the last prediction (empty: none) and how far it moved
  double predicted_step_ = 0;
  std::vector<double> last_t_;  // the last point evaluated, its value, whether it had a cycle
  double last_value_ = kNaN, last_measure_ = kNaN;
  bool have_last_ = false, last_ok_ = false, last_gradient_ok_ = false;
  EventCrossing last_crossing_;  // of the last cycle found (min_event_rate)
  Eigen::VectorXd scratch_;
  // stride map and derivatives (constraints; inner with gradients)
  std::unique_ptr<StrideMap> map_;
  std::unique_ptr<StrideJacobian> jac_;
  Eigen::VectorXd y_base_, y_in_, p_eval_, v_;
  Eigen::VectorXd xl_, xu_, row_scale_;
  double objective_scale_ = 1;
  bool have_ = false, have_jac_ = false, stride_ok_ = false;
  StrideResult stride_, guess_stride_;
  StrideJacobianResult jres_;
};

struct Callback {
  Run* run;
  nlopt_opt opt;
  std::string error;
};

// SIGINT or SIGTERM (core/interrupt.h): the strides of every later evaluation would stop at once
// and count as points without a gait, so the optimizer stops instead; its caller reports the
// interrupt.
bool StopIfInterrupted(Callback* cb) {
  if (!InterruptRequested()) return false;
  nlopt_force_stop(cb->opt);
  return true;
}

double InnerF(unsigned, const double* x, double* grad, void* data) {
  auto* cb = static_cast<Callback*>(data);
  if (StopIfInterrupted(cb)) return kNaN;
  try {
    return cb->run->InnerObjective(x, grad);
  } catch (const std::exception& e) {
    cb->error = e.what();
    nlopt_force_stop(cb->opt);
    return kNaN;
  }
}

double ConstrainedF(unsigned, const double* x, double* grad, void* data) {
  auto* cb = static_cast<Callback*>(data);
  if (StopIfInterrupted(cb)) return kNaN;
  try {
    return cb->run->ConstrainedObjective(x, grad);
  } catch (const std::exception& e) {
    cb->error = e.what();
    nlopt_force_stop(cb->opt);
    return kNaN;
  }
}

double StabilityF(unsigned, const double* x, double*, void* data) {
  auto* cb = static_cast<Callback*>(data);
  try {
    return cb->run->InnerStabilityConstraint(x);
  } catch (const std::exception& e) {
    cb->error = e.what();
    nlopt_force_stop(cb->opt);
    return kNaN;
  }
}

double CrossingF(unsigned, const double* x, double* grad, void* data) {
  auto* cb = static_cast<Callback*>(data);
  try {
    return cb->run->InnerCrossingConstraint(x, grad);
  } catch (const std::exception& e) {
    cb->error = e.what();
    nlopt_force_stop(cb->opt);
    return kNaN;
  }
}

void ConstraintsF(unsigned m, double* result, unsigned, const double* x, double* grad,
                  void* data) {
  auto* cb = static_cast<Callback*>(data);
  try {
    cb->run->Constraints(m, result, x, grad);
  } catch (const std::exception& e) {
    cb->error = e.what();
    nlopt_force_stop(cb->opt);
  }
}

// Central differences of the functions NLopt sees, in its scaled variables, with this step: at
// rtol 1e-10 it balances truncation (h^2) against the strides' noise (rtol / h).
constexpr double kCheckStep = 1e-3;

// Keeps the worst entry of a row of exact and central derivatives.
void CompareRow(const std::string& function, const Eigen::VectorXd& exact,
                const Eigen::VectorXd& central, const std::vector<std::string>& variables,
                GradientCheck* g) {
  const double row = central.cwiseAbs().maxCoeff();
  for (Eigen::Index c = 0; c < exact.size(); ++c) {
    const double scale = std::max(std::abs(central[c]), 1e-3 * row);
    const double err = scale > 0 ? std::abs(exact[c] - central[c]) / scale
                                 : std::abs(exact[c] - central[c]);
    ++g->entries;
    if (!(err <= g->error)) {
      g->error = err;
      g->function = function;
      g->variable = variables[static_cast<size_t>(c)];
      g->exact = exact[c];
      g->central = central[c];
    }
  }
}

// The exact gradients at the start x against central differences (OptimizeOptions::
// check_gradients). A failed evaluation leaves computed false with the reason in `function`.
GradientCheck CheckGradients(Run* run, bool constrained, std::vector<double> x,
                             const OptimizeOptions& options, const HybridModel& model,
                             const std::vector<int>& vary) {
  GradientCheck g;
  g.step = kCheckStep;
  g.error = -1;
  const int n = static_cast<int>(x.size()), k = static_cast<int>(vary.size());
  std::vector<std::string> names;
  if (constrained) {
    for (int i : run->map().free_states()) names.push_back(model.continuous_states()[i].name);
  }
  for (int i : vary) names.push_back(model.parameters()[i].name);
  auto fail = [&](const std::string& why) {
    g = GradientCheck{};
    g.function = why;
    return g;
  };
  if (!constrained) {
    Eigen::VectorXd exact(k), central(k);
    if (!std::isfinite(run->InnerObjective(x.data(), exact.data())) ||
        run->rejected() > 0) {
      return fail("no gradient at the start gait");
    }
    for (int c = 0; c < k; ++c) {
      std::vector<double> a = x, b = x;
      a[static_cast<size_t>(c)] += kCheckStep;
      b[static_cast<size_t>(c)] -= kCheckStep;
      double fa = 0, fb = 0;
      if (!run->InnerValue(a.data(), &fa) || !run->InnerValue(b.data(), &fb)) {
        return fail("no cycle at the stencil point of " + names[static_cast<size_t>(c)]);
      }
      central[c] = (fa - fb) / (2 * kCheckStep);
    }
    CompareRow(options.objective, exact, central, names, &g);
    if (options.min_event_rate) {
      run->InnerCrossingConstraint(x.data(), exact.data());
      for (int c = 0; c < k; ++c) {
        std::vector<double> a = x, b = x;
        a[static_cast<size_t>(c)] += kCheckStep;
        b[static_cast<size_t>(c)] -= kCheckStep;
        double fa = 0, fb = 0;
        if (!run->InnerCrossingValue(a.data(), &fa) || !run->InnerCrossingValue(b.data(), &fb)) {
          return fail("no crossing at the stencil point of " + names[static_cast<size_t>(c)]);
        }
        central[c] = (fa - fb) / (2 * kCheckStep);
      }
      CompareRow("event rate", exact, central, names, &g);
    }
  } else {
    const unsigned m = static_cast<unsigned>(run->map().periodic_states().size());
    Eigen::VectorXd fexact(n), fcentral(n);
    Eigen::MatrixXd cexact(n, m), ccentral(n, m);  // column r: constraint r's gradient
    Eigen::VectorXd cv(m), ca(m), cb(m);
    run->ConstrainedObjective(x.data(), fexact.data());
    if (!run->Stride(x.data(), true)) return fail("the stride at the start failed");
    run->Constraints(m, cv.data(), x.data(), cexact.data());
    for (int c = 0; c < n; ++c) {
      std::vector<double> a = x, b = x;
      a[static_cast<size_t>(c)] += kCheckStep;
      b[static_cast<size_t>(c)] -= kCheckStep;
      const double fa = run->ConstrainedObjective(a.data(), nullptr);
      const bool oka = run->Stride(a.data(), false);
      run->Constraints(m, ca.data(), a.data(), nullptr);
      const double fb = run->ConstrainedObjective(b.data(), nullptr);
      const bool okb = run->Stride(b.data(), false);
      run->Constraints(m, cb.data(), b.data(), nullptr);
      if (!oka || !okb) return fail("a stride of the stencil of " + names[static_cast<size_t>(c)] + " failed");
      fcentral[c] = (fa - fb) / (2 * kCheckStep);
      ccentral.row(c) = (ca - cb).transpose() / (2 * kCheckStep);
    }
    CompareRow(options.objective, fexact, fcentral, names, &g);
    for (unsigned r = 0; r < m; ++r) {
      const int i = run->map().periodic_states()[r];
      CompareRow("periodicity of " + model.continuous_states()[i].name, cexact.col(r),
                 ccentral.col(r), names, &g);
    }
  }
  g.computed = true;
  return g;
}

// NLopt's algorithm on the run from x (NLopt's variables, its bounds the unit box) to its end
// point in *x; an evaluation's exception stops it, its text in *error.
nlopt_result RunNlopt(Run* runp, const OptimizeOptions& options, bool constrained,
                      std::vector<double>* xp, std::string* error) {
  Run& run = *runp;
  std::vector<double>& x = *xp;
  const std::vector<double> xl(x.size(), 0.0), xu(x.size(), 1.0);
  const unsigned n = static_cast<unsigned>(x.size());
  Nlopt opt(ToNlopt(options.algorithm), n);
  std::unique_ptr<Nlopt> local;
  Callback cb{&run, opt.opt, ""};
  nlopt_set_lower_bounds(opt.opt, xl.data());
  nlopt_set_upper_bounds(opt.opt, xu.data());
  nlopt_set_maxeval(opt.opt, options.max_evaluations);
  nlopt_set_xtol_rel(opt.opt, options.relative_tolerance);
  if (constrained) {
    nlopt_set_min_objective(opt.opt, ConstrainedF, &cb);
    const unsigned m = static_cast<unsigned>(run.map().periodic_states().size());
    // The scaled constraints' tolerance: the periodicity tolerance on the unscaled residual.
    std::vector<double> tol(m);
    for (unsigned r = 0; r < m; ++r) tol[r] = options.periodicity_tolerance / run.row_scale()[r];
    nlopt_add_equality_mconstraint(opt.opt, m, ConstraintsF, &cb, tol.data());
    if (options.algorithm == OptimizeAlgorithm::kAuglag) {
      local = std::make_unique<Nlopt>(NLOPT_LD_SLSQP, n);
      nlopt_set_xtol_rel(local->opt, options.relative_tolerance);
      nlopt_set_local_optimizer(opt.opt, local->opt);
    }
  } else {
    nlopt_set_min_objective(opt.opt, InnerF, &cb);
    if (options.max_multiplier) {
      nlopt_add_inequality_constraint(opt.opt, StabilityF, &cb, kBoundTolerance);
    }
    if (options.min_event_rate) {
      nlopt_add_inequality_constraint(opt.opt, CrossingF, &cb, kBoundTolerance);
    }
    if (UsesGradients(options.algorithm)) nlopt_set_ftol_rel(opt.opt, kGradientFtol);
    std::vector<double> step(n, options.initial_step);
    nlopt_set_initial_step(opt.opt, step.data());
  }
  double fval = kNaN;
  const nlopt_result code = nlopt_optimize(opt.opt, x.data(), &fval);
  *error = cb.error;
  return code;
}

// BFGS (box_bfgs.h) on the inner formulation from the scaled parameters x to its last iterate in
// *x: a point without a gait has no value (its penalty is not shown to the algorithm). The stop
// is told in NLopt's codes.
nlopt_result RunBoxBfgs(Run* run, const OptimizeOptions& options, std::vector<double>* x,
                        std::string* error) {
  const Eigen::Index k = static_cast<Eigen::Index>(x->size());
  BoxBfgsOptions bo;
  bo.max_evaluations = options.max_evaluations;
  bo.xtol_rel = options.relative_tolerance;
  bo.ftol_rel = kGradientFtol;
  const BoxValue value = [run](const Eigen::VectorXd& t, double* f) {
    ThrowIfInterrupted("the optimization finished");  // its strides would stop at once
    *f = run->InnerObjective(t.data(), nullptr);
    return run->last_ok();
  };
  const BoxGradient gradient = [run, k](const Eigen::VectorXd& t, Eigen::VectorXd* g) {
    g->resize(k);
    run->InnerObjective(t.data(), g->data());
    if (!run->last_gradient_ok()) run->RevertWarm();
    return run->last_gradient_ok();
  };
  BoxBfgsResult r;
  try {
    r = MinimizeBoxBfgs(value, gradient, Eigen::Map<const Eigen::VectorXd>(x->data(), k),
                        Eigen::VectorXd::Zero(k), Eigen::VectorXd::Ones(k), bo);
  } catch (const std::exception& e) {
    *error = e.what();
    return NLOPT_FORCED_STOP;
  }
  std::copy(r.x.data(), r.x.data() + k, x->begin());
  switch (r.stop) {
    case BoxBfgsStop::kGradient:
      return NLOPT_SUCCESS;
    case BoxBfgsStop::kFtol:
      return NLOPT_FTOL_REACHED;
    case BoxBfgsStop::kXtol:
      return NLOPT_XTOL_REACHED;
    case BoxBfgsStop::kMaxEvaluations:
      return NLOPT_MAXEVAL_REACHED;
    case BoxBfgsStop::kNoStartValue:
      break;
  }
  return NLOPT_FAILURE;
}

}  // namespace

bool UsesGradients(OptimizeAlgorithm a) {
  return a == OptimizeAlgorithm::kSlsqp || a == OptimizeAlgorithm::kAuglag ||
         a == OptimizeAlgorithm::kMma || a == OptimizeAlgorithm::kCcsaq ||
         a == OptimizeAlgorithm::kLbfgs || a == OptimizeAlgorithm::kBfgs;
}

PeriodicityFormulation DefaultFormulation(OptimizeAlgorithm a) {
  return a == OptimizeAlgorithm::kSlsqp || a == OptimizeAlgorithm::kAuglag
             ? PeriodicityFormulation::kConstraints
             : PeriodicityFormulation::kInner;
}

bool OptimizeOptions::IsValid(std::string* why) const {
  std::string reason, sub;
  if (objective.empty()) {
    reason = "objective is empty; name a stride output (e.g. COT)";
  } else if (vary.empty()) {
    reason = "vary is empty; name at least one parameter to vary";
  } else if (!option::kMaxEvals.Accepts(max_evaluations)) {
    reason = "max_evaluations = " + std::to_string(max_evaluations) + " " +
             option::kMaxEvals.RangeText();
  } else if (!(relative_tolerance > 0 && relative_tolerance < 1)) {
    reason = "relative_tolerance = " + NumberForMessage(relative_tolerance) +
             " is out of range (0, 1)";
  } else if (!(periodicity_tolerance > 0 && periodicity_tolerance < 1)) {
    reason = "periodicity_tolerance = " + NumberForMessage(periodicity_tolerance) +
             " is out of range (0, 1)";
  } else if (!cycle.IsValid(&sub)) {
    reason = "cycle: " + sub;
  } else if (cycle.shooting == Shooting::kMultiple &&
             formulation() == PeriodicityFormulation::kConstraints) {
    reason = "multiple shooting is for the inner cycle search; with periodicity as constraints "
             "the cycle's start is one set of variables; use periodicity inner or single shooting";
  } else if (formulation() == PeriodicityFormulation::kConstraints &&
             algorithm != OptimizeAlgorithm::kSlsqp && algorithm != OptimizeAlgorithm::kAuglag) {
    reason = std::string("periodicity as constraints needs algorithm slsqp or auglag, not ") +
             ToString(algorithm) + "; choose one of them or periodicity inner";
  } else if (algorithm == OptimizeAlgorithm::kAuglag &&
             formulation() != PeriodicityFormulation::kConstraints) {
    reason = "auglag handles periodicity as constraints only; drop periodicity inner or choose "
             "slsqp, mma, ccsaq or lbfgs";
  } else if (!option::kStarts.Accepts(starts)) {
    reason = "starts = " + std::to_string(starts) + " " + option::kStarts.RangeText();
  } else if (threads < 0) {
    reason = "threads = " + std::to_string(threads) + " is negative; give 0 (all cores) or more";
  } else if (!ValidOption(option::kInitialStep, initial_step, &sub)) {
    reason = sub;
  } else if (max_multiplier && !ValidOption(option::kMaxMultiplier, *max_multiplier, &sub)) {
    reason = sub;
  } else if (max_multiplier && algorithm != OptimizeAlgorithm::kCobyla) {
    reason = std::string("max_multiplier needs algorithm cobyla (derivative-free, with inequality "
                         "constraints), not ") + ToString(algorithm);
  } else if (min_event_rate && !ValidOption(option::kMinEventRate, *min_event_rate, &sub)) {
    reason = sub;
  } else if (min_event_rate && (formulation() != PeriodicityFormulation::kInner ||
                                algorithm == OptimizeAlgorithm::kLbfgs ||
                                algorithm == OptimizeAlgorithm::kBobyqa ||
                                algorithm == OptimizeAlgorithm::kNelderMead ||
                                algorithm == OptimizeAlgorithm::kSbplx)) {
    reason = std::string("min_event_rate needs the inner formulation with slsqp, mma, ccsaq, "
                         "cobyla or bfgs, not ") + ToString(algorithm) + " (" +
             ToString(formulation()) + "); give periodicity inner or one of them";
  } else if (objective == kMaxAbsMultiplierObjective && UsesGradients(algorithm)) {
    reason = std::string("objective max_abs_multiplier needs a derivative-free algorithm (bobyqa, "
                         "cobyla, neldermead, sbplx), not ") + ToString(algorithm) +
             ": the multipliers' gradients would need second derivatives of the stride";
  } else if (check_gradients && starts != 1) {
    reason = "check_gradients checks the one start; drop starts or the check";
  } else if (check_gradients && !UsesGradients(algorithm)) {
    reason = std::string("check_gradients needs a gradient algorithm (slsqp, auglag, mma, "
                         "ccsaq, lbfgs), not ") + ToString(algorithm);
  } else {
    for (const ParameterBounds& b : bounds) {
      if (!std::isfinite(b.lower) || !std::isfinite(b.upper)) {
        reason = "bounds of '" + b.name + "' are not finite; give finite LO:HI";
      } else if (!(b.lower < b.upper)) {
        reason = "bounds of '" + b.name + "' are inverted or empty (" +
                 NumberForMessage(b.lower) + ":" + NumberForMessage(b.upper) +
                 "); give LO < HI";
      }
      if (!reason.empty()) break;
    }
    if (reason.empty()) return true;
  }
  if (why) *why = reason;
  return false;
}

namespace {

// Whether "optimized" needs the objective below the start's: not when max_multiplier excludes the
// start gait, whose objective is then no reference.
bool MustImprove(const OptimizeResult& r) {
  return !r.options.max_multiplier ||
         r.start_stability_measure <= *r.options.max_multiplier * (1 + kBoundTolerance);
}

// One optimization from the parameters p (the varied ones inside [lo, hi]) into *out, whose
// options, objective, varied names and bounds are set.
void OptimizeFrom(const HybridModel& model, const Eigen::VectorXd& y_guess,
                  const Eigen::VectorXd& z, const Eigen::VectorXd& p,
                  const OptimizeOptions& options, const std::vector<int>& vary,
                  const Eigen::VectorXd& lo, const Eigen::VectorXd& hi,
                  const OptimizeCallback& progress, OptimizeResult* out) {
  OptimizeResult& result = *out;
  const int k = static_cast<int>(vary.size());
  result.start_values.resize(k);
  for (int j = 0; j < k; ++j) result.start_values[j] = p[vary[static_cast<size_t>(j)]];
  // The gait at the start parameters.
  CycleOptions inner = options.cycle;
  inner.compute_floquet = false;
  // The cycle re-checked at the end: with its multipliers as asked, exact ones for stability.
  CycleOptions recheck = options.cycle;
  if (options.stability()) {
    // Every inner cycle with the exact monodromy matrix (from the search's last stride), the
    // multiplier along the flow as the stride map's 0, so that it bounds nothing.
    for (CycleOptions* c : {&inner, &recheck}) {
      c->compute_floquet = true;
      c->floquet.method = FloquetMethod::kExact;
      c->floquet.flow_multiplier = FlowMultiplier::kStrideMap;
    }
  }
  result.start_cycle = FindCycle(model, y_guess, z, p, inner);
  if (!result.start_cycle.converged()) {
    result.status = OptimizeStatus::kNoStartGait;
    result.message = "no limit cycle at the start parameters (" +
                     std::string(ToString(result.start_cycle.status)) + "): " +
                     result.start_cycle.message;
    result.final_values = result.start_values;
    return;
  }
  const int obj = options.objective == kMaxAbsMultiplierObjective
                      ? -1 : model.OutputIndex(options.objective);
  // The reported objective: the output, or the true largest modulus (the optimizer sees phi_64).
  auto objective_of = [obj](const CycleResult& c) {
    if (obj >= 0) return c.outputs[obj];
    return c.floquet_computed && c.floquet.ok() ? c.floquet.max_abs : kNaN;
  };
  result.start_objective = objective_of(result.start_cycle);
  result.start_crossing =
      SmallestCrossing(model, result.start_cycle.events, result.start_cycle.parameters);
  if (options.stability()) {
    result.start_stability_measure = StabilityMeasure(result.start_cycle);
    result.start_max_abs_multiplier = result.start_cycle.floquet.max_abs;
    if (!std::isfinite(result.start_stability_measure)) {
      result.status = OptimizeStatus::kNoStartGait;
      result.message = "the start gait's Floquet multipliers failed: " +
                       result.start_cycle.floquet.message;
      result.final_values = result.start_values;
      return;
    }
  }

  const Eigen::VectorXd& zz = z;
  const Eigen::VectorXd& pp = p;
  Run run(model, zz, pp, options, vary, lo, hi, progress);
  run.Seed(obj < 0 ? result.start_stability_measure : result.start_objective,
           result.start_stability_measure, pp, result.start_cycle.state);
  std::vector<double> t(static_cast<size_t>(k));
  for (int j = 0; j < k; ++j) t[static_cast<size_t>(j)] = (result.start_values[j] - lo[j]) / (hi[j] - lo[j]);
  run.t0_ = t;

  const bool constrained = options.formulation() == PeriodicityFormulation::kConstraints;
  std::vector<double> x;  // NLopt's variables, in the unit box
  int nf = 0;
  if (constrained) {
    std::string failure;
    if (!run.SetConstrained(inner, result.start_cycle.state, result.start_objective, &x,
                            &failure)) {
      result.status = OptimizeStatus::kFailed;
      result.message = "the derivatives at the start gait failed: " + failure;
      result.final_values = result.start_values;
      return;
    }
    nf = static_cast<int>(run.map().free_states().size());
    x.resize(static_cast<size_t>(nf));
  } else {
    CycleOptions trial = inner;
    if (UsesGradients(options.algorithm)) {
      // Gradient algorithms: a short budget for the search. From the tangent predictor a cycle
      // that exists converges in a few Newton steps, and a trial point without one fails
      // cheaply, so that the algorithm shrinks its step.
      trial.max_iterations = std::min(trial.max_iterations, kTrialIterations);
    }
    run.SetInner(trial, result.start_cycle.state, UsesGradients(options.algorithm));
  }
  for (int j = 0; j < k; ++j) {
    x.push_back(t[static_cast<size_t>(j)]);
  }
  if (options.check_gradients) {
    result.gradient_check = CheckGradients(&run, constrained, x, options, model, vary);
    result.final_values = result.start_values;
    result.cycle = result.start_cycle;
    result.periodicity_residual = result.start_cycle.residual;
    result.final_objective = result.start_objective;
    const GradientCheck& g = result.gradient_check;
    if (g.computed) {
      result.status = OptimizeStatus::kGradientsChecked;
      result.message = std::to_string(g.entries) + " derivatives compared with central "
                       "differences (step " + NumberForMessage(g.step, 3) + "); worst: d " +
                       g.function + " / d " + g.variable + " exact " +
                       NumberForMessage(g.exact, 10) + ", central " +
                       NumberForMessage(g.central, 10) + ", relative error " +
                       NumberForMessage(g.error, 3);
    } else {
      result.status = OptimizeStatus::kFailed;
      result.message = "the gradient check failed: " + g.function;
    }
    return;
  }
  std::string error;
  const nlopt_result code = options.algorithm == OptimizeAlgorithm::kBfgs
                                ? RunBoxBfgs(&run, options, &x, &error)
                                : RunNlopt(&run, options, constrained, &x, &error);
  result.nlopt_result = static_cast<int>(code);
  result.nlopt_result_name = Describe(code).name;
  result.nlopt_result_meaning = Describe(code).meaning;
  result.evaluations = run.evaluations();
  result.rejected = run.rejected();
  if (!error.empty()) {
    result.status = OptimizeStatus::kFailed;
    result.message = "an evaluation failed: " + error;
    result.final_values = result.start_values;
    return;
  }

  // The final point is NLopt's x. Its gait is found again with the full cycle options (Floquet
  // multipliers): from x's states in the constraint formulation (which may miss periodicity by the
  // constraint tolerance), from the last cycle found otherwise.
  // With max_multiplier the final point is the best feasible one evaluated (COBYLA's last iterate
  // may miss the bound by its tolerance).
  Eigen::VectorXd p_final = run.Parameters(x.data() + nf);
  Eigen::VectorXd warm = run.have_best() ? run.best_state() : result.start_cycle.state;
  if (constrained) warm = run.States(x.data());
  if (options.max_multiplier && run.have_best()) p_final = run.best_parameters();
  // BFGS ends on its iterate, the last point with a gradient (a lower trial point whose
  // gradient failed it did not move to), found again from that point's cycle.
  if (options.algorithm == OptimizeAlgorithm::kBfgs && run.gradient_state().size() > 0) {
    warm = run.gradient_state();
  }
  result.final_values.resize(k);
  for (int j = 0; j < k; ++j) result.final_values[j] = p_final[vary[static_cast<size_t>(j)]];
  result.cycle = FindCycle(model, warm, zz, p_final, recheck);
  result.periodicity_residual = result.cycle.residual;
  if (result.cycle.converged()) {
    result.final_objective = objective_of(result.cycle);
    result.final_crossing =
        SmallestCrossing(model, result.cycle.events, result.cycle.parameters);
  }
  result.final_stability_measure = StabilityMeasure(result.cycle);
  if (result.cycle.floquet_computed && result.cycle.floquet.ok()) {
    result.final_max_abs_multiplier = result.cycle.floquet.max_abs;
  }
  const std::string summary = std::to_string(result.evaluations) + " evaluations (" +
                              std::to_string(result.rejected) + " without a gait), NLopt " +
                              result.nlopt_result_name + ": " + result.nlopt_result_meaning;
  if (code < 0 && code != NLOPT_ROUNDOFF_LIMITED) {
    result.status = OptimizeStatus::kFailed;
    result.message = "NLopt failed after " + summary;
  } else if (!result.cycle.converged() ||
             !(result.periodicity_residual <= options.periodicity_tolerance)) {
    result.status = OptimizeStatus::kNotPeriodic;
    result.message = "the final gait is not periodic to " +
                     NumberForMessage(options.periodicity_tolerance, 3) + " (" +
                     result.cycle.message + ") after " + summary;
  } else if (options.max_multiplier &&
             !(result.final_stability_measure <= *options.max_multiplier * (1 + kBoundTolerance))) {
    result.status = OptimizeStatus::kBoundViolated;
    result.message = "the final gait's stability measure " +
                     NumberForMessage(result.final_stability_measure, 8) + " (max |multiplier| " +
                     NumberForMessage(result.final_max_abs_multiplier, 8) +
                     ") exceeds max_multiplier " + NumberForMessage(*options.max_multiplier, 8) +
                     " after " + summary;
  } else if (MustImprove(result) &&
             !(result.final_objective <
               result.start_objective - kImprovement * std::abs(result.start_objective))) {
    result.status = OptimizeStatus::kNotImproved;
    result.message = options.objective + " did not fall: " +
                     NumberForMessage(result.start_objective, 12) + " at the start, " +
                     NumberForMessage(result.final_objective, 12) + " at the end, after " + summary;
  } else {
    result.status = OptimizeStatus::kOptimized;
    result.message = options.objective + " " + NumberForMessage(result.start_objective, 8) +
                     " -> " + NumberForMessage(result.final_objective, 8) + " after " + summary;
  }
}

// A uniform draw in [0, 1) from the generator's top 53 bits: the same numbers everywhere (the
// standard distributions' algorithms are the library's choice).
double Uniform(std::mt19937_64* rng) { return static_cast<double>((*rng)() >> 11) * 0x1.0p-53; }

StartOutcome OutcomeOf(const OptimizeResult& r) {
  StartOutcome s;
  s.status = r.status;
  s.message = r.message;
  s.start_values = r.start_values;
  s.final_values = r.final_values;
  s.start_objective = r.start_objective;
  s.final_objective = r.final_objective;
  s.periodicity_residual = r.periodicity_residual;
  s.final_max_abs_multiplier = r.final_max_abs_multiplier;
  s.evaluations = r.evaluations;
  return s;
}

// options.starts optimizations (the given p, then random points within [lo, hi] drawn in order
// from the seed), each into its own slot, on a pool of threads; the best periodic final gait is
// the result.
OptimizeResult MultiStart(const HybridModel& model, const Eigen::VectorXd& y_guess,
                          const Eigen::VectorXd& z, const Eigen::VectorXd& p,
                          const OptimizeOptions& options, const std::vector<int>& vary,
                          const Eigen::VectorXd& lo, const Eigen::VectorXd& hi,
                          const OptimizeCallback& progress, const OptimizeResult& base) {
  const int n = options.starts, k = static_cast<int>(vary.size());
  std::vector<Eigen::VectorXd> points(static_cast<size_t>(n), p);
  std::mt19937_64 rng(options.seed);
  for (int s = 1; s < n; ++s) {
    for (int j = 0; j < k; ++j) {
      points[static_cast<size_t>(s)][vary[static_cast<size_t>(j)]] =
          lo[j] + Uniform(&rng) * (hi[j] - lo[j]);
    }
  }
  std::vector<OptimizeResult> results(static_cast<size_t>(n), base);
  std::mutex mutex;
  std::atomic<int> next{0};
  auto work = [&] {
    for (int s = next++; s < n; s = next++) {
      OptimizeCallback each;
      if (progress) {
        each = [&, s](const OptimizeProgress& pr) {
          const std::lock_guard<std::mutex> lock(mutex);
          OptimizeProgress q = pr;
          q.start = s;
          progress(q);
        };
      }
      OptimizeResult& r = results[static_cast<size_t>(s)];
      try {
        OptimizeFrom(model, y_guess, z, points[static_cast<size_t>(s)], options, vary, lo, hi,
                     each, &r);
      } catch (const std::exception& e) {
        r.status = OptimizeStatus::kFailed;
        r.message = e.what();
      }
    }
  };
  const int cores = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  const int threads = std::min(n, options.threads > 0 ? options.threads : cores);
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();

  // The best start: the lowest objective of a final gait that passed the periodicity re-check
  // (the first of equals).
  int best = -1;
  for (int s = 0; s < n; ++s) {
    const OptimizeResult& r = results[static_cast<size_t>(s)];
    const bool periodic = r.cycle.converged() &&
                          r.periodicity_residual <= options.periodicity_tolerance &&
                          std::isfinite(r.final_objective) &&
                          r.status != OptimizeStatus::kFailed &&
                          r.status != OptimizeStatus::kBoundViolated;
    if (periodic && (best < 0 || r.final_objective <
                                     results[static_cast<size_t>(best)].final_objective)) {
      best = s;
    }
  }
  const OptimizeResult& first = results[0];
  OptimizeResult out = results[static_cast<size_t>(std::max(best, 0))];
  out.starts.clear();
  out.evaluations = out.rejected = 0;
  constexpr int kStatuses = static_cast<int>(OptimizeStatus::kBoundViolated) + 1;
  int counts[kStatuses] = {};
  for (const OptimizeResult& r : results) {
    out.starts.push_back(OutcomeOf(r));
    out.evaluations += r.evaluations;
    out.rejected += r.rejected;
    ++counts[std::min(static_cast<int>(r.status), kStatuses - 1)];
  }
  out.best_start = best;
  if (best > 0 && first.status != OptimizeStatus::kNoStartGait) {
    out.start_objective = first.start_objective;
    out.start_values = first.start_values;
    out.start_cycle = first.start_cycle;
    out.start_stability_measure = first.start_stability_measure;
    out.start_max_abs_multiplier = first.start_max_abs_multiplier;
    if ((out.status == OptimizeStatus::kOptimized ||
         out.status == OptimizeStatus::kNotImproved) && MustImprove(out)) {
      out.status =
          out.final_objective < out.start_objective - kImprovement * std::abs(out.start_objective)
              ? OptimizeStatus::kOptimized
              : OptimizeStatus::kNotImproved;
    }
  } else if (best < 0 && out.status != OptimizeStatus::kNoStartGait) {
    out.status = OptimizeStatus::kNotPeriodic;
  }
  std::string tally;
  for (int st = 0; st < kStatuses; ++st) {
    if (counts[st] == 0) continue;
    tally += (tally.empty() ? "" : ", ") + std::to_string(counts[st]) + " " +
             ToString(static_cast<OptimizeStatus>(st));
  }
  out.message = std::to_string(n) + " starts (" + tally + "); " +
                (best < 0 ? std::string("none ended on a periodic gait; the first: ")
                          : "the best is start " + std::to_string(best) + ": " +
                                options.objective + " " +
                                NumberForMessage(out.start_objective, 8) + " -> " +
                                NumberForMessage(out.final_objective, 8) + "; its run: ") +
                results[static_cast<size_t>(std::max(best, 0))].message;
  return out;
}

}  // namespace

OptimizeResult Optimize(const HybridModel& model, const Eigen::Ref<const Eigen::VectorXd>& y_guess,
                        const Eigen::Ref<const Eigen::VectorXd>& z,
                        const Eigen::Ref<const Eigen::VectorXd>& p, const OptimizeOptions& options,
                        const OptimizeCallback& progress) {
  std::string why;
  if (!options.IsValid(&why)) throw InvalidArgument("invalid optimize options: " + why);
  const std::string owner = "model " + model.name();
  Require(p.size() == model.np() && z.size() == model.nz() && y_guess.size() == model.ny(),
          "state or parameter sizes do not match " + owner);
  if (options.objective != kMaxAbsMultiplierObjective) {
    model.OutputIndex(options.objective);  // throws UnknownName
  }
  const std::vector<int> vary = model.parameters().IndicesOf(options.vary, owner);
  for (const ParameterBounds& b : options.bounds) {
    const int i = model.parameters().IndexOf(b.name, owner);
    Require(std::find(vary.begin(), vary.end(), i) != vary.end(),
            "bounds are given for '" + b.name +
                "', which is not varied; add it to the varied parameters or drop its bounds");
  }
  model.CheckParameters(p.data());

  OptimizeResult result;
  result.options = options;
  result.objective = options.objective;
  result.varied = options.vary;
  const int k = static_cast<int>(vary.size());
  Eigen::VectorXd lo(k), hi(k);
  for (int j = 0; j < k; ++j) {
    const Variable& var = model.parameters()[vary[static_cast<size_t>(j)]];
    const double v = p[vary[static_cast<size_t>(j)]];
    const ParameterBounds* given = nullptr;
    for (const ParameterBounds& b : options.bounds) {
      if (b.name == var.name) given = &b;
    }
    if (given) {
      lo[j] = given->lower;
      hi[j] = given->upper;
      for (double end : {lo[j], hi[j]}) {
        std::string out_why;
        const bool inside = var.InBounds(end, &out_why);
        Require(inside, "a bound of parameter " + out_why + " of " + owner +
                            "; keep the bounds inside the parameter's range");
      }
      Require(v >= lo[j] && v <= hi[j],
              "the start value " + NumberForMessage(v) + " of '" + var.name +
                  "' lies outside its bounds " + NumberForMessage(lo[j]) + ":" +
                  NumberForMessage(hi[j]) + "; widen the bounds or start inside them");
    } else {
      const double d = std::max(std::abs(v), 0.1);
      lo[j] = std::max(v - d, var.lower);
      hi[j] = std::min(v + d, var.upper);
      if (var.lower_open && lo[j] == var.lower) lo[j] = var.lower + 1e-3 * (hi[j] - var.lower);
      if (var.upper_open && hi[j] == var.upper) hi[j] = var.upper - 1e-3 * (var.upper - lo[j]);
    }
    result.bounds.push_back({var.name, lo[j], hi[j]});
  }

  nlopt_srand(20111);  // deterministic runs (the local algorithms used draw no random numbers)
  if (options.starts == 1) {
    OptimizeFrom(model, y_guess, z, p, options, vary, lo, hi, progress, &result);
    result.starts = {OutcomeOf(result)};
    return result;
  }
  return MultiStart(model, y_guess, z, p, options, vary, lo, hi, progress, result);
}

}  // namespace hybridgait
