// Internal to the cycles layer: the periodic-orbit residual of the stride map as a Ceres cost
// function (StrideCost, with its own Jacobian from central differences or exact sensitivities), and
// the iteration callback that stops Ceres once the accepted point is a cycle (StopWhenConverged).
#pragma once

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include <ceres/ceres.h>
#include <Eigen/Dense>

#include "hybridgait/core/errors.h"
#include "hybridgait/cycles/cycle.h"
#include "hybridgait/poincare/stride_jacobian.h"

namespace hybridgait::cycles_internal {

inline double MaxAbs(const Eigen::VectorXd& v) { return v.size() ? v.cwiseAbs().maxCoeff() : 0.0; }

// max_i |r_i| / max(1, |ref_i|): the residual measured against residual_tolerance.
inline double ScaledResidual(const Eigen::VectorXd& r, const Eigen::VectorXd& ref) {
  double worst = 0;
  for (int i = 0; i < r.size(); ++i) worst = std::max(worst, std::abs(r[i]) / std::max(1.0, std::abs(ref[i])));
  return worst;
}

// The residual r(x) = [P(y0)_periodic - y0_periodic; extra equations] as a Ceres cost function
// that computes its own Jacobian (central differences of the stride map, or exact sensitivities).
class StrideCost final : public ceres::CostFunction {
 public:
  // `jacobian` (on `map`, exact or not as options.jacobian says) is the caller's, so that its
  // sensitivity memory lives across searches.
  StrideCost(StrideMap& map, const CycleOptions& options, const Eigen::VectorXd& y_base,
             const Eigen::VectorXd& z, const Eigen::VectorXd& p_base, StrideJacobian* jacobian)
      : map_(map), options_(options), y_base_(y_base), z_(z), p_base_(p_base), jac_(jacobian) {
    n_ = map_.num_unknowns();
    m_ = static_cast<int>(map_.periodic_states().size() + options_.extra_equations.size());
    set_num_residuals(m_);
    mutable_parameter_block_sizes()->push_back(n_);
    for (const ExtraEquation& e : options_.extra_equations) {
      outputs_.push_back(map_.model().OutputIndex(e.output));
    }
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
    cache_one_pass_ = computed_one_pass_;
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
  // One pass (exact Jacobian, Dormand-Prince): residual evaluations that integrated their stride
  // with the sensitivities, and how many of those gave the Jacobian of an accepted point. The
  // rest were rejected candidates (or the final point, whose Jacobian is not needed). The first
  // candidate and those after a rejected one are evaluated plainly (EvaluateImpl).
  long one_pass_evaluations() const { return one_pass_evaluations_; }
  long one_pass_jacobians() const { return one_pass_jacobians_; }
  const std::string& last_failure() const { return last_failure_; }

 private:
  bool EvaluateImpl(const double* xp, double* residuals, double* jac) {
    const Eigen::VectorXd x = Eigen::Map<const Eigen::VectorXd>(xp, n_);
    // Ceres evaluates a candidate without a Jacobian and asks for the Jacobian at it only if it
    // accepts it. One pass pays the sensitivities of every candidate, and a rejected one can cost
    // many times an accepted one (a walker that falls runs to t_max: 3400 steps against 110 for
    // the compass gait). So a candidate integrates its sensitivities only if the candidate before
    // it was accepted; the first one of a search (the first step from a guess, the likeliest to
    // fail) and every one after a rejection are evaluated plainly, and if accepted get the
    // two-pass Jacobian. The start point always needs its Jacobian, so it is one-pass.
    if (jac == nullptr) {
      if (candidate_pending_) one_pass_next_ = false;  // the last candidate was rejected
      candidate_pending_ = true;
      pending_x_ = x;
    } else {
      one_pass_next_ = candidate_pending_ && x == pending_x_;  // an accepted candidate
      candidate_pending_ = false;
    }
    Eigen::VectorXd r(m_);
    if (!Residual(x, &r, &cache_stride_)) return false;
    Eigen::Map<Eigen::VectorXd>(residuals, m_) = r;
    if (!jac) return true;
    converged_ = ScaledResidual(r, cache_ref_) <= options_.residual_tolerance;
    // Already a cycle: the iteration callback stops Ceres right after this evaluation, so no
    // further step is taken from this Jacobian; reuse the last one rather than spend 2n strides.
    if (!(converged_ && have_jacobian_)) {
      Eigen::MatrixXd j(m_, n_);
      if (cache_one_pass_) {
        // The derivatives came with the residual at x (Residual just ran at x).
        if (!Rows(cache_d_, &j)) return false;
        ++one_pass_jacobians_;
      } else {
        const StrideResult center = cache_stride_;
        if (!Jacobian(x, center, &j)) return false;
      }
      jacobian_ = j;
      have_jacobian_ = true;
    }
    Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(jac, m_,
                                                                                       n_) =
        jacobian_;
    return true;
  }

  bool Compute(const Eigen::VectorXd& x, Eigen::VectorXd* r, StrideResult* stride) {
    computed_one_pass_ = false;
    Eigen::VectorXd y0, p;
    map_.Unpack(x, y_base_, z_, p_base_, &y0, &p);
    if (!y0.allFinite()) {
      Fail("completing the section gave a non-finite state");
      return false;
    }
    if (jac_->one_pass() && one_pass_next_) {
      computed_one_pass_ = true;
      // The stride and its derivatives from one integration; they stay with this point (cache_d_)
      // for its Jacobian, which then integrates nothing.
      Eigen::VectorXd y_in;
      InputsAt(x, &y_in, &p);
      jac_->ApplyAndCompute(y_in, z_, p, map_.free_states(), map_.free_parameters(), stride,
                            &cache_d_);
      ++one_pass_evaluations_;
    } else {
      map_.Apply(y0, z_, p, stride);
    }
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
    Eigen::VectorXd y_in, p;
    InputsAt(x, &y_in, &p);
    StrideJacobianResult d;
    jac_->Compute(y_in, z_, p, center, map_.free_states(), map_.free_parameters(), &d);
    return Rows(d, j);
  }

  // The stride's inputs at x: the free states written into the base state (not yet completed on
  // the section: StrideJacobian completes it, with the completion's Jacobian), the free
  // parameters into the base parameters.
  void InputsAt(const Eigen::VectorXd& x, Eigen::VectorXd* y_in, Eigen::VectorXd* p) const {
    *y_in = y_base_;
    *p = p_base_;
    int c = 0;
    for (int i : map_.free_states()) (*y_in)[i] = x[c++];
    for (int i : map_.free_parameters()) (*p)[i] = x[c++];
  }

  // The residual's rows of the stride-map derivatives d.
  bool Rows(const StrideJacobianResult& d, Eigen::MatrixXd* j) {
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
  StrideJacobian* jac_;
  bool have_cache_ = false, cache_ok_ = false;
  Eigen::VectorXd cache_x_, cache_r_, cache_ref_, ref_;
  StrideResult cache_stride_;
  StrideJacobianResult cache_d_;  // one pass: the derivatives at cache_x_
  bool cache_one_pass_ = false, computed_one_pass_ = false;
  // The one-pass policy: the last candidate evaluated, whether it still awaits its Jacobian, and
  // whether the next evaluation integrates its sensitivities.
  bool candidate_pending_ = false, one_pass_next_ = true;
  Eigen::VectorXd pending_x_;
  long one_pass_evaluations_ = 0, one_pass_jacobians_ = 0;
  Eigen::MatrixXd jacobian_;
  bool have_jacobian_ = false;
  bool converged_ = false;
  long failures_ = 0;
  std::string last_failure_;
};

// The trust-region options of a cycle search (single or multiple shooting).
inline ceres::Solver::Options SearchSolverOptions(const CycleOptions& options) {
  ceres::Solver::Options so;
  so.minimizer_type = ceres::TRUST_REGION;
  so.trust_region_strategy_type = options.trust_region == TrustRegionStrategy::kDogleg
                                      ? ceres::DOGLEG
                                      : ceres::LEVENBERG_MARQUARDT;
  so.linear_solver_type = ceres::DENSE_QR;
  // Start close to Gauss-Newton: the stride map's Jacobian is accurate, but near a walking gait it
  // is far from normal (entries ~5, smallest singular value ~0.1 for the simplest walker), so
  // Ceres' default LM damping (1e-4 diag(J'J)) would cost a quarter of the smallest eigenvalue of
  // J'J and make convergence linear. Ceres shrinks the radius when a step fails.
  so.initial_trust_region_radius = 1e7;
  so.max_num_iterations = options.max_iterations;
  // Convergence is decided by the residual (the iteration callbacks); Ceres' own tests only catch
  // stagnation.
  so.function_tolerance = 1e-16;
  so.gradient_tolerance = 1e-20;
  so.parameter_tolerance = 1e-16;
  so.logging_type = ceres::SILENT;
  so.minimizer_progress_to_stdout = false;
  so.num_threads = 1;
  return so;
}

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

}  // namespace hybridgait::cycles_internal
