#include "hybridgait/optimize/optimize.h"

#include <algorithm>
#include <cmath>
#include <memory>

#include <nlopt.h>

#include "hybridgait/core/errors.h"
#include "hybridgait/core/option_schema.h"
#include "hybridgait/poincare/stride_jacobian.h"

namespace hybridgait {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct AlgorithmName {
  OptimizeAlgorithm algorithm;
  const char* name;
};
constexpr AlgorithmName kAlgorithms[] = {
    {OptimizeAlgorithm::kBobyqa, "bobyqa"},         {OptimizeAlgorithm::kCobyla, "cobyla"},
    {OptimizeAlgorithm::kNelderMead, "neldermead"}, {OptimizeAlgorithm::kSbplx, "sbplx"},
    {OptimizeAlgorithm::kSlsqp, "slsqp"},           {OptimizeAlgorithm::kAuglag, "auglag"},
};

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

// The optimization in progress: parameter scaling, evaluations, the best point.
class Run {
 public:
  Run(const HybridModel& model, const Eigen::VectorXd& z, const Eigen::VectorXd& p,
      const OptimizeOptions& o, const std::vector<int>& vary, const Eigen::VectorXd& lo,
      const Eigen::VectorXd& hi, const OptimizeCallback& progress)
      : model_(model), z_(z), p_(p), o_(o), vary_(vary), lo_(lo), hi_(hi), progress_(progress),
        objective_(model.OutputIndex(o.objective)) {}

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

  // ---- inner periodic solve ----
  double InnerObjective(const double* t) {
    const Eigen::VectorXd p = Parameters(t);
    OptimizeProgress pr;
    pr.evaluation = ++evaluations_;
    double value = kNaN;
    try {
      model_.CheckParameters(p.data());
      const CycleResult c = inner_->Find(warm_, z_, p);
      if (c.converged() && std::isfinite(c.outputs[objective_])) {
        value = c.outputs[objective_];
        warm_ = c.state;
        pr.violation = c.residual;
      }
    } catch (const InvalidArgument&) {
      // outside the model's domain: rejected like a point without a gait
    }
    if (std::isnan(value)) {
      ++rejected_;
      pr.rejected = true;
      // Worse than everything seen, so the algorithm moves away from here.
      value = worst_ + std::max(1.0, std::abs(worst_));
    } else {
      Record(value, p, warm_);
    }
    pr.objective = pr.rejected ? kNaN : value;
    pr.best = best_;
    if (progress_) progress_(pr);
    return value;
  }

  // ---- periodicity as constraints: v = [free states; scaled varied parameters] ----
  // Evaluates the stride (and its Jacobian when asked) at v, cached by value.
  bool Stride(const double* v, bool jacobian) {
    const int nf = static_cast<int>(map_->free_states().size());
    const int n = nf + num_varied();
    Eigen::Map<const Eigen::VectorXd> vv(v, n);
    if (have_ && vv == v_ && (!jacobian || have_jac_)) return stride_ok_;
    if (!(have_ && vv == v_)) {
      v_ = vv;
      have_ = true;
      have_jac_ = false;
      y_in_ = y_base_;
      for (int i = 0; i < nf; ++i) y_in_[map_->free_states()[static_cast<size_t>(i)]] = v[i];
      p_eval_ = Parameters(v + nf);
      stride_ok_ = false;
      try {
        model_.CheckParameters(p_eval_.data());
        map_->Apply(y_in_, z_, p_eval_, &stride_);
        stride_ok_ = stride_.ok() && std::isfinite(stride_.outputs[objective_]);
      } catch (const InvalidArgument&) {
      }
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
    if (jacobian && stride_ok_) {
      std::vector<int> params(vary_.begin(), vary_.end());
      jac_->Compute(y_in_, z_, p_eval_, stride_, map_->free_states(), params, &jres_);
      have_jac_ = jres_.ok;
      if (!jres_.ok) stride_ok_ = false;
    }
    return stride_ok_;
  }
  double Violation() const {
    double worst = 0;
    for (int i : map_->periodic_states()) {
      worst = std::max(worst, std::abs(stride_.y_end[i] - stride_.y_start[i]));
    }
    return worst;
  }
  double ConstrainedObjective(const double* v, double* grad) {
    const int nf = static_cast<int>(map_->free_states().size());
    const int n = nf + num_varied();
    if (!Stride(v, grad != nullptr)) {
      if (grad) std::fill(grad, grad + n, 0.0);
      return worst_ + std::max(1.0, std::abs(worst_));
    }
    if (grad) {
      for (int c = 0; c < n; ++c) grad[c] = jres_.doutputs(objective_, c) * Scale(c, nf);
    }
    return stride_.outputs[objective_];
  }
  void Constraints(unsigned m, double* result, const double* v, double* grad) {
    const int nf = static_cast<int>(map_->free_states().size());
    const int n = nf + num_varied();
    const std::vector<int>& per = map_->periodic_states();
    if (!Stride(v, grad != nullptr)) {
      std::fill(result, result + m, 1e3);
      if (grad) std::fill(grad, grad + static_cast<size_t>(m) * n, 0.0);
      return;
    }
    for (unsigned r = 0; r < m; ++r) {
      const int i = per[r];
      result[r] = stride_.y_end[i] - stride_.y_start[i];
      if (grad) {
        for (int c = 0; c < n; ++c) {
          grad[r * static_cast<unsigned>(n) + static_cast<unsigned>(c)] =
              (jres_.dyend(i, c) - jres_.dystart(i, c)) * Scale(c, nf);
        }
      }
    }
  }
  // d/dt of a scaled parameter column, 1 for a state column.
  double Scale(int c, int nf) const {
    return c < nf ? 1.0 : hi_[c - nf] - lo_[c - nf];
  }

  void SetInner(const CycleOptions& co, const Eigen::VectorXd& warm) {
    inner_ = std::make_unique<CycleFinder>(model_, co);
    warm_ = warm;
  }
  void SetConstrained(const CycleOptions& co, const Eigen::VectorXd& y_base) {
    map_ = std::make_unique<StrideMap>(model_, co.stride_map);
    jac_ = std::make_unique<StrideJacobian>(*map_, /*exact=*/true, co.jacobian_relative_step);
    y_base_ = y_base;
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
  void Seed(double value, const Eigen::VectorXd& p, const Eigen::VectorXd& state) {
    worst_ = value;
    Record(value, p, state);
  }

  int evaluations() const { return evaluations_; }
  int rejected() const { return rejected_; }
  double best() const { return best_; }
  const Eigen::VectorXd& best_parameters() const { return best_p_; }
  const Eigen::VectorXd& best_state() const { return best_state_; }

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
  Eigen::VectorXd warm_;
  // constrained
  std::unique_ptr<StrideMap> map_;
  std::unique_ptr<StrideJacobian> jac_;
  Eigen::VectorXd y_base_, y_in_, p_eval_, v_;
  bool have_ = false, have_jac_ = false, stride_ok_ = false;
  StrideResult stride_;
  StrideJacobianResult jres_;
};

struct Callback {
  Run* run;
  nlopt_opt opt;
  std::string error;
};

double InnerF(unsigned, const double* x, double*, void* data) {
  auto* cb = static_cast<Callback*>(data);
  try {
    return cb->run->InnerObjective(x);
  } catch (const std::exception& e) {
    cb->error = e.what();
    nlopt_force_stop(cb->opt);
    return kNaN;
  }
}

double ConstrainedF(unsigned, const double* x, double* grad, void* data) {
  auto* cb = static_cast<Callback*>(data);
  try {
    return cb->run->ConstrainedObjective(x, grad);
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

}  // namespace

const char* ToString(OptimizeAlgorithm a) {
  for (const AlgorithmName& n : kAlgorithms) {
    if (n.algorithm == a) return n.name;
  }
  return "unknown";
}

OptimizeAlgorithm ParseOptimizeAlgorithm(std::string_view name) {
  std::vector<std::string> names;
  for (const AlgorithmName& n : kAlgorithms) {
    if (name == n.name) return n.algorithm;
    names.emplace_back(n.name);
  }
  throw UnknownName("unknown optimization algorithm '" + std::string(name) + "'; known: " +
                    JoinNames(names));
}

bool UsesConstraints(OptimizeAlgorithm a) {
  return a == OptimizeAlgorithm::kSlsqp || a == OptimizeAlgorithm::kAuglag;
}

const char* ToString(OptimizeStatus s) {
  switch (s) {
    case OptimizeStatus::kOptimized:
      return "optimized";
    case OptimizeStatus::kNoStartGait:
      return "no_start_gait";
    case OptimizeStatus::kNotPeriodic:
      return "not_periodic";
    case OptimizeStatus::kFailed:
      return "failed";
  }
  return "unknown";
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

OptimizeResult Optimize(const HybridModel& model, const Eigen::Ref<const Eigen::VectorXd>& y_guess,
                        const Eigen::Ref<const Eigen::VectorXd>& z,
                        const Eigen::Ref<const Eigen::VectorXd>& p, const OptimizeOptions& options,
                        const OptimizeCallback& progress) {
  std::string why;
  if (!options.IsValid(&why)) throw InvalidArgument("invalid optimize options: " + why);
  const std::string owner = "model " + model.name();
  Require(p.size() == model.np() && z.size() == model.nz() && y_guess.size() == model.ny(),
          "state or parameter sizes do not match " + owner);
  model.OutputIndex(options.objective);  // throws UnknownName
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
  result.start_values.resize(k);
  for (int j = 0; j < k; ++j) {
    const Variable& var = model.parameters()[vary[static_cast<size_t>(j)]];
    const double v = p[vary[static_cast<size_t>(j)]];
    result.start_values[j] = v;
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

  // The gait at the start parameters.
  CycleOptions inner = options.cycle;
  inner.compute_floquet = false;
  result.start_cycle = FindCycle(model, y_guess, z, p, inner);
  if (!result.start_cycle.converged()) {
    result.status = OptimizeStatus::kNoStartGait;
    result.message = "no limit cycle at the start parameters (" +
                     std::string(ToString(result.start_cycle.status)) + "): " +
                     result.start_cycle.message;
    result.final_values = result.start_values;
    return result;
  }
  const int obj = model.OutputIndex(options.objective);
  result.start_objective = result.start_cycle.outputs[obj];

  const Eigen::VectorXd zz = z, pp = p;
  Run run(model, zz, pp, options, vary, lo, hi, progress);
  run.Seed(result.start_objective, pp, result.start_cycle.state);
  std::vector<double> t(static_cast<size_t>(k));
  for (int j = 0; j < k; ++j) t[static_cast<size_t>(j)] = (result.start_values[j] - lo[j]) / (hi[j] - lo[j]);

  nlopt_srand(20111);  // deterministic runs
  const bool constrained = UsesConstraints(options.algorithm);
  std::vector<double> x, xl, xu;
  int nf = 0;
  if (constrained) {
    run.SetConstrained(inner, result.start_cycle.state);
    nf = static_cast<int>(run.map().free_states().size());
    for (int i : run.map().free_states()) {
      const double v = result.start_cycle.state[i];
      const double d = std::max(0.2, 0.5 * std::abs(v));
      x.push_back(v);
      xl.push_back(v - d);
      xu.push_back(v + d);
    }
  } else {
    run.SetInner(inner, result.start_cycle.state);
  }
  for (int j = 0; j < k; ++j) {
    x.push_back(t[static_cast<size_t>(j)]);
    xl.push_back(0.0);
    xu.push_back(1.0);
  }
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
    const std::vector<double> tol(m, options.periodicity_tolerance);
    nlopt_add_equality_mconstraint(opt.opt, m, ConstraintsF, &cb, tol.data());
    if (options.algorithm == OptimizeAlgorithm::kAuglag) {
      local = std::make_unique<Nlopt>(NLOPT_LD_SLSQP, n);
      nlopt_set_xtol_rel(local->opt, options.relative_tolerance);
      nlopt_set_local_optimizer(opt.opt, local->opt);
    }
  } else {
    nlopt_set_min_objective(opt.opt, InnerF, &cb);
    std::vector<double> step(n, 0.1);
    nlopt_set_initial_step(opt.opt, step.data());
  }
  double fval = kNaN;
  const nlopt_result code = nlopt_optimize(opt.opt, x.data(), &fval);
  result.nlopt_result = static_cast<int>(code);
  result.nlopt_result_name = Describe(code).name;
  result.nlopt_result_meaning = Describe(code).meaning;
  result.evaluations = run.evaluations();
  result.rejected = run.rejected();
  if (!cb.error.empty()) {
    result.status = OptimizeStatus::kFailed;
    result.message = "an evaluation failed: " + cb.error;
    result.final_values = result.start_values;
    return result;
  }

  // The final point is NLopt's x. Its gait is found again with the full cycle options (Floquet
  // multipliers): from x's states in the constraint formulation (which may miss periodicity by the
  // constraint tolerance), from the last cycle found otherwise.
  Eigen::VectorXd p_final = run.Parameters(x.data() + nf);
  Eigen::VectorXd warm = run.best_state();
  if (constrained) {
    for (int i = 0; i < nf; ++i) warm[run.map().free_states()[static_cast<size_t>(i)]] = x[static_cast<size_t>(i)];
  }
  result.final_values.resize(k);
  for (int j = 0; j < k; ++j) result.final_values[j] = p_final[vary[static_cast<size_t>(j)]];
  result.cycle = FindCycle(model, warm, zz, p_final, options.cycle);
  result.periodicity_residual = result.cycle.residual;
  if (result.cycle.converged()) result.final_objective = result.cycle.outputs[obj];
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
  } else {
    result.status = OptimizeStatus::kOptimized;
    result.message = options.objective + " " + NumberForMessage(result.start_objective, 8) +
                     " -> " + NumberForMessage(result.final_objective, 8) + " after " + summary;
  }
  return result;
}

}  // namespace hybridgait
