#include "hybridgait/cycles/cycle.h"

#include <algorithm>
#include <cmath>

#include <ceres/ceres.h>
#include <Eigen/Dense>

#include "hybridgait/core/errors.h"
#include "hybridgait/core/option_schema.h"
#include "hybridgait/cycles/stride_jacobian.h"

namespace hybridgait {

const char* ToString(TrustRegionStrategy s) {
  switch (s) {
    case TrustRegionStrategy::kLevenbergMarquardt:
      return "lm";
    case TrustRegionStrategy::kDogleg:
      return "dogleg";
  }
  return "unknown";
}

const char* ToString(CycleJacobian j) {
  switch (j) {
    case CycleJacobian::kCentralDifference:
      return "central_difference";
    case CycleJacobian::kExact:
      return "exact";
  }
  return "unknown";
}

const char* ToString(CycleStatus s) {
  switch (s) {
    case CycleStatus::kConverged:
      return "converged";
    case CycleStatus::kFellFromGuess:
      return "fell_from_guess";
    case CycleStatus::kStrideFailed:
      return "stride_failed";
    case CycleStatus::kSingularJacobian:
      return "singular_jacobian";
    case CycleStatus::kMaxIterations:
      return "max_iterations";
    case CycleStatus::kNoConvergence:
      return "no_convergence";
  }
  return "unknown";
}

bool CycleOptions::IsValid(std::string* why) const {
  std::string reason;
  std::string sub;
  if (!stride_map.IsValid(&sub)) {
    reason = "stride_map: " + sub;
  } else if (!floquet.IsValid(&sub)) {
    reason = "floquet: " + sub;
  } else if (!(jacobian_relative_step > 0 && jacobian_relative_step <= 1e-2)) {
    reason = "jacobian_relative_step = " + NumberForMessage(jacobian_relative_step, 3) +
             " is out of range (0, 1e-2]; 1e-6 is best at rtol 1e-10";
  } else if (!option::kMaxIterations.Accepts(max_iterations)) {
    reason = "max_iterations = " + std::to_string(max_iterations) + " " +
             option::kMaxIterations.RangeText();
  } else if (!(residual_tolerance > 0 && std::isfinite(residual_tolerance))) {
    reason = "residual_tolerance = " + NumberForMessage(residual_tolerance, 3) +
             " must be finite and > 0 (e.g. 1e-9 at rtol 1e-10)";
  } else if (!(singular_tolerance >= 0 && singular_tolerance < 1)) {
    reason = "singular_tolerance = " + NumberForMessage(singular_tolerance, 3) +
             " is out of range [0, 1)";
  } else {
    for (const ExtraEquation& e : extra_equations) {
      if (!std::isfinite(e.target)) {
        reason = "extra equation " + e.output + " has a non-finite target; give a finite value";
        break;
      }
    }
    if (reason.empty()) return true;
  }
  if (why) *why = reason;
  return false;
}

namespace {

double MaxAbs(const Eigen::VectorXd& v) { return v.size() ? v.cwiseAbs().maxCoeff() : 0.0; }

// max_i |r_i| / max(1, |ref_i|): the residual measured against residual_tolerance.
double ScaledResidual(const Eigen::VectorXd& r, const Eigen::VectorXd& ref) {
  double worst = 0;
  for (int i = 0; i < r.size(); ++i) worst = std::max(worst, std::abs(r[i]) / std::max(1.0, std::abs(ref[i])));
  return worst;
}

// The residual r(x) = [P(y0)_periodic - y0_periodic; extra equations] as a Ceres cost function
// that computes its own Jacobian (central differences of the stride map, or exact sensitivities).
class StrideCost final : public ceres::CostFunction {
 public:
  StrideCost(StrideMap& map, const CycleOptions& options, const Eigen::VectorXd& y_base,
             const Eigen::VectorXd& z, const Eigen::VectorXd& p_base)
      : map_(map), options_(options), y_base_(y_base), z_(z), p_base_(p_base) {
    n_ = map_.num_unknowns();
    m_ = static_cast<int>(map_.periodic_states().size() + options_.extra_equations.size());
    set_num_residuals(m_);
    mutable_parameter_block_sizes()->push_back(n_);
    for (const ExtraEquation& e : options_.extra_equations) {
      outputs_.push_back(map_.model().OutputIndex(e.output));
    }
    jac_ = std::make_unique<StrideJacobian>(map_, options_.jacobian == CycleJacobian::kExact,
                                            options_.jacobian_relative_step);
  }

  // Residual at x, cached by value of x: Ceres evaluates a candidate, then (if it accepts it) the
  // same point again with its Jacobian.
  bool Residual(const Eigen::VectorXd& x, Eigen::VectorXd* r, StrideResult* stride) {
    if (have_cache_ && x == cache_x_) {
      *r = cache_r_;
      if (stride != &cache_stride_) *stride = cache_stride_;
      return cache_ok_;
    }
    const bool ok = Compute(x, r, stride);
    cache_x_ = x;
    cache_r_ = *r;
    cache_ref_ = ref_;
    cache_ok_ = ok;
    if (stride != &cache_stride_) cache_stride_ = *stride;
    have_cache_ = true;
    return ok;
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    return const_cast<StrideCost*>(this)->EvaluateImpl(parameters[0], residuals,
                                                        jacobians ? jacobians[0] : nullptr);
  }

  const Eigen::MatrixXd& last_jacobian() const { return jacobian_; }
  bool have_jacobian() const { return have_jacobian_; }
  bool converged_at_last_jacobian() const { return converged_; }
  // max |r_i| / max(1, |ref_i|) at the last point passed to Residual().
  double scaled_residual() const { return ScaledResidual(cache_r_, cache_ref_); }
  bool any_failure() const { return failures_ > 0; }
  const std::string& last_failure() const { return last_failure_; }

 private:
  bool EvaluateImpl(const double* xp, double* residuals, double* jac) {
    const Eigen::VectorXd x = Eigen::Map<const Eigen::VectorXd>(xp, n_);
    Eigen::VectorXd r(m_);
    if (!Residual(x, &r, &cache_stride_)) return false;
    Eigen::Map<Eigen::VectorXd>(residuals, m_) = r;
    if (!jac) return true;
    converged_ = ScaledResidual(r, cache_ref_) <= options_.residual_tolerance;
    // Already a cycle: the iteration callback stops Ceres right after this evaluation, so no
    // further step is taken from this Jacobian; reuse the last one rather than spend 2n strides.
    if (!(converged_ && have_jacobian_)) {
      Eigen::MatrixXd j(m_, n_);
      const StrideResult center = cache_stride_;
      if (!Jacobian(x, center, &j)) return false;
      jacobian_ = j;
      have_jacobian_ = true;
    }
    Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(jac, m_,
                                                                                       n_) =
        jacobian_;
    return true;
  }

  bool Compute(const Eigen::VectorXd& x, Eigen::VectorXd* r, StrideResult* stride) {
    Eigen::VectorXd y0, p;
    map_.Unpack(x, y_base_, z_, p_base_, &y0, &p);
    if (!y0.allFinite()) {
      Fail("completing the section gave a non-finite state");
      return false;
    }
    map_.Apply(y0, z_, p, stride);
    if (!stride->ok()) {
      Fail(stride->message);
      return false;
    }
    int k = 0;
    ref_.resize(m_);
    for (int i : map_.periodic_states()) {
      ref_[k] = stride->y_start[i];
      (*r)[k++] = stride->y_end[i] - stride->y_start[i];
    }
    for (size_t e = 0; e < outputs_.size(); ++e) {
      ref_[k] = options_.extra_equations[e].target;
      (*r)[k++] = stride->outputs[outputs_[e]] - options_.extra_equations[e].target;
    }
    if (!r->allFinite()) {
      Fail("the residual is not finite");
      return false;
    }
    return true;
  }

  void Fail(const std::string& why) {
    ++failures_;
    last_failure_ = why;
  }

  // Rows: periodic states (d y_end - d y_start), then the extra equations' outputs; columns: the
  // free states, then the free parameters (StrideJacobian: exact or central differences).
  bool Jacobian(const Eigen::VectorXd& x, const StrideResult& center, Eigen::MatrixXd* j) {
    Eigen::VectorXd y_in = y_base_, p = p_base_;
    const std::vector<int>& fs = map_.free_states();
    const std::vector<int>& fp = map_.free_parameters();
    int c = 0;
    for (int i : fs) y_in[i] = x[c++];
    for (int i : fp) p[i] = x[c++];
    StrideJacobianResult d;
    jac_->Compute(y_in, z_, p, center, fs, fp, &d);
    if (!d.ok) {
      Fail(d.message);
      return false;
    }
    int k = 0;
    for (int i : map_.periodic_states()) j->row(k++) = d.dyend.row(i) - d.dystart.row(i);
    for (int o : outputs_) j->row(k++) = d.doutputs.row(o);
    return true;
  }

  StrideMap& map_;
  const CycleOptions& options_;
  Eigen::VectorXd y_base_, z_, p_base_;
  int n_ = 0, m_ = 0;
  std::vector<int> outputs_;  // output index of each extra equation
  std::unique_ptr<StrideJacobian> jac_;
  bool have_cache_ = false, cache_ok_ = false;
  Eigen::VectorXd cache_x_, cache_r_, cache_ref_, ref_;
  StrideResult cache_stride_;
  Eigen::MatrixXd jacobian_;
  bool have_jacobian_ = false;
  bool converged_ = false;
  long failures_ = 0;
  std::string last_failure_;
};

// Stops Ceres as soon as the accepted point is a cycle to the requested tolerance.
class StopWhenConverged final : public ceres::IterationCallback {
 public:
  explicit StopWhenConverged(const StrideCost& cost) : cost_(cost) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& /*summary*/) override {
    return cost_.converged_at_last_jacobian() ? ceres::SOLVER_TERMINATE_SUCCESSFULLY
                                              : ceres::SOLVER_CONTINUE;
  }

 private:
  const StrideCost& cost_;
};

}  // namespace

CycleFinder::CycleFinder(const HybridModel& model, CycleOptions options)
    : model_(model), options_(std::move(options)) {
  std::string why;
  if (!options_.IsValid(&why)) throw InvalidArgument("CycleOptions: " + why);
  map_ = std::make_unique<StrideMap>(model_, options_.stride_map);
  const int n = map_->num_unknowns();
  const int m =
      static_cast<int>(map_->periodic_states().size() + options_.extra_equations.size());
  Require(n >= 1, "CycleOptions: model " + model_.name() +
                      " has no unknowns for the search; name free states (stride_map.free_states) "
                      "or free parameters");
  Require(m >= n, "CycleOptions: " + std::to_string(m) + " equations (periodic states and extra "
                      "equations) for " + std::to_string(n) + " unknowns (" +
                      JoinNames(map_->UnknownNames()) +
                      "): underdetermined; add one extra equation (e.g. stride_time) per free "
                      "parameter or make more states periodic");
  for (const ExtraEquation& e : options_.extra_equations) model_.OutputIndex(e.output);
}

CycleFinder::~CycleFinder() = default;

CycleResult CycleFinder::Find(const Eigen::Ref<const Eigen::VectorXd>& y_guess,
                              const Eigen::Ref<const Eigen::VectorXd>& z,
                              const Eigen::Ref<const Eigen::VectorXd>& p) {
  StrideMap& map = *map_;
  const Eigen::VectorXd y_base = map.Complete(y_guess, z, p);  // checks sizes and finiteness
  const Eigen::VectorXd zz = z, pp = p;
  const long strides_before = map.strides_simulated();
  CycleResult result;
  result.options = options_;
  result.unknown_names = map.UnknownNames();
  for (int i : map.periodic_states()) {
    result.residual_names.push_back(model_.continuous_states()[i].name);
  }
  for (const ExtraEquation& e : options_.extra_equations) result.residual_names.push_back(e.output);
  result.discrete_state = zz;

  StrideCost cost(map, options_, y_base, zz, pp);
  Eigen::VectorXd x = map.Pack(y_base, pp);
  Eigen::VectorXd r(static_cast<int>(result.residual_names.size()));
  StrideResult stride;

  auto fill_point = [&](const Eigen::VectorXd& xv) {
    result.unknowns = xv;
    map.Unpack(xv, y_base, zz, pp, &result.state, &result.parameters);
    const bool ok = cost.Residual(xv, &r, &stride);
    if (ok) {
      result.residuals = r;
      result.residual = MaxAbs(r);
      result.stride_time = stride.stride_time;
      result.outputs = stride.outputs;
      for (int i = 0; i < model_.num_outputs(); ++i) {
        if (model_.outputs()[static_cast<size_t>(i)].name == "speed") result.speed = stride.outputs[i];
      }
      result.events = stride.simulation.events;
    }
    return ok;
  };

  if (!fill_point(x)) {
    result.status = CycleStatus::kFellFromGuess;
    result.message = "the stride from the initial guess failed: " + cost.last_failure() +
                     "; try a guess closer to a gait";
    result.strides_simulated = map.strides_simulated() - strides_before;
    return result;
  }

  ceres::Problem::Options problem_options;
  problem_options.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  problem.AddResidualBlock(&cost, nullptr, x.data());
  ceres::Solver::Options so;
  so.minimizer_type = ceres::TRUST_REGION;
  so.trust_region_strategy_type = options_.trust_region == TrustRegionStrategy::kDogleg
                                      ? ceres::DOGLEG
                                      : ceres::LEVENBERG_MARQUARDT;
  so.linear_solver_type = ceres::DENSE_QR;
  // Start close to Gauss-Newton: the stride map's Jacobian is accurate, but near a walking gait it
  // is far from normal (entries ~5, smallest singular value ~0.1 for the simplest walker), so
  // Ceres' default LM damping (1e-4 diag(J'J)) would cost a quarter of the smallest eigenvalue of
  // J'J and make convergence linear. Ceres shrinks the radius when a step fails.
  so.initial_trust_region_radius = 1e7;
  so.max_num_iterations = options_.max_iterations;
  // Convergence is decided by the residual (StopWhenConverged); Ceres' own tests only catch
  // stagnation.
  so.function_tolerance = 1e-16;
  so.gradient_tolerance = 1e-20;
  so.parameter_tolerance = 1e-16;
  so.logging_type = ceres::SILENT;
  so.minimizer_progress_to_stdout = false;
  so.num_threads = 1;
  StopWhenConverged stop(cost);
  so.callbacks.push_back(&stop);
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  result.solver_report = summary.BriefReport();
  result.iterations = summary.num_successful_steps + summary.num_unsuccessful_steps;

  fill_point(x);
  result.strides_simulated = map.strides_simulated() - strides_before;

  double rcond = 1;
  if (cost.have_jacobian()) {
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(cost.last_jacobian());
    const auto& s = svd.singularValues();
    rcond = s.size() && s[0] > 0 ? s[s.size() - 1] / s[0] : 0.0;
  }
  const std::string where = " after " + std::to_string(result.iterations) + " iterations and " +
                            std::to_string(result.strides_simulated) + " strides";
  const double scaled = cost.scaled_residual();  // fill_point(x) evaluated x last
  if (scaled <= options_.residual_tolerance) {
    result.status = CycleStatus::kConverged;
    result.message = "converged: max |residual| " + NumberForMessage(result.residual, 3) + " (relative " +
                     NumberForMessage(scaled, 3) + " <= " + NumberForMessage(options_.residual_tolerance, 3) + ")" + where;
  } else if (rcond < options_.singular_tolerance) {
    result.status = CycleStatus::kSingularJacobian;
    result.message = "the Jacobian of the residual is singular (reciprocal condition number " +
                     NumberForMessage(rcond, 3) + ") with max |residual| " +
                     NumberForMessage(result.residual, 3) + where +
                     ": no isolated cycle here; check the free states, free parameters and "
                     "extra equations";
  } else if (summary.termination_type == ceres::NO_CONVERGENCE) {
    result.status = CycleStatus::kMaxIterations;
    result.message = "no cycle within " + std::to_string(options_.max_iterations) +
                     " iterations: max |residual| " + NumberForMessage(result.residual, 3) + where;
  } else if (cost.any_failure()) {
    result.status = CycleStatus::kStrideFailed;
    result.message = "strides failed during the search (last: " + cost.last_failure() +
                     ") and the solver found no way around; max |residual| " +
                     NumberForMessage(result.residual, 3) + where;
  } else {
    result.status = CycleStatus::kNoConvergence;
    result.message = "the solver stopped without a cycle (" + summary.message +
                     "): max |residual| " + NumberForMessage(result.residual, 3) + where;
  }

  if (result.converged() && options_.compute_floquet) {
    result.floquet =
        ComputeFloquet(map, result.state, zz, result.parameters, options_.floquet);
    result.floquet_computed = true;
  }
  return result;
}

CycleResult FindCycle(const HybridModel& model, const Eigen::Ref<const Eigen::VectorXd>& y_guess,
                      const Eigen::Ref<const Eigen::VectorXd>& z,
                      const Eigen::Ref<const Eigen::VectorXd>& p, const CycleOptions& options) {
  CycleFinder finder(model, options);
  return finder.Find(y_guess, z, p);
}

}  // namespace hybridgait
