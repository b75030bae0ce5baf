#include "hybridgait/cycles/cycle.h"

#include <algorithm>
#include <cmath>

#include <ceres/ceres.h>
#include <Eigen/Dense>

#include "hybridgait/core/errors.h"
#include "hybridgait/core/option_schema.h"
#include "hybridgait/poincare/stride_jacobian.h"
#include "multiple_shooting.h"
#include "stride_cost.h"

namespace hybridgait {

namespace {

using cycles_internal::MaxAbs;
using cycles_internal::StopWhenConverged;
using cycles_internal::StrideCost;

}  // namespace

CycleFinder::CycleFinder(const HybridModel& model, CycleOptions options)
    : model_(model), options_(std::move(options)) {
  std::string why;
  if (!options_.IsValid(&why)) throw InvalidArgument("invalid cycle search options: " + why);
  map_ = std::make_unique<StrideMap>(model_, options_.stride_map);
  const int n = map_->num_unknowns();
  const int m =
      static_cast<int>(map_->periodic_states().size() + options_.extra_equations.size());
  Require(n >= 1, "model " + model_.name() +
                      " has no unknowns for the search; name free states (stride_map.free_states) "
                      "or free parameters");
  Require(m >= n, std::to_string(m) + " equations (periodic states and extra "
                      "equations) for " + std::to_string(n) + " unknowns (" +
                      JoinNames(map_->UnknownNames()) +
                      "): underdetermined; add one extra equation (e.g. stride_time) per free "
                      "parameter or make more states periodic");
  for (const ExtraEquation& e : options_.extra_equations) model_.OutputIndex(e.output);
  jacobian_ = std::make_unique<StrideJacobian>(*map_, options_.jacobian == CycleJacobian::kExact,
                                               options_.jacobian_relative_step);
  floquet_ = std::make_unique<FloquetCalculator>(*map_);
  if (options_.shooting == Shooting::kMultiple) {
    const int segments = options_.segments > 0 ? options_.segments : options_.stride_map.strides;
    StrideMapOptions segment_options = options_.stride_map;
    segment_options.strides = options_.stride_map.strides / segments;
    segment_map_ = std::make_unique<StrideMap>(model_, segment_options);
    segment_jacobian_ = std::make_unique<StrideJacobian>(
        *segment_map_, options_.jacobian == CycleJacobian::kExact, options_.jacobian_relative_step);
    multiple_ = std::make_unique<cycles_internal::MultipleShooting>(
        *segment_map_, *segment_jacobian_, options_, segments);
  }
}

CycleFinder::~CycleFinder() = default;

CycleResult CycleFinder::Find(const Eigen::Ref<const Eigen::VectorXd>& y_guess,
                              const Eigen::Ref<const Eigen::VectorXd>& z,
                              const Eigen::Ref<const Eigen::VectorXd>& p) {
  StrideMap& map = *map_;
  const Eigen::VectorXd y_base = map.Complete(y_guess, z, p);  // checks sizes and finiteness
  const Eigen::VectorXd zz = z, pp = p;
  // Strides of the search: the maps', and those integrated with their sensitivities in one pass.
  auto strides_total = [&] {
    return map.strides_simulated() + jacobian_->one_pass_strides() +
           (segment_map_ ? segment_map_->strides_simulated() : 0);
  };
  const long strides_before = strides_total();
  auto strides_since = [&] { return strides_total() - strides_before; };
  CycleResult result;
  result.options = options_;
  result.unknown_names = map.UnknownNames();
  for (int i : map.periodic_states()) {
    result.residual_names.push_back(model_.continuous_states()[i].name);
  }
  for (const ExtraEquation& e : options_.extra_equations) result.residual_names.push_back(e.output);
  result.discrete_state = zz;
  result.segments = multiple_ ? multiple_->segments() : 1;

  StrideCost cost(map, options_, y_base, zz, pp, jacobian_.get());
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

  // Multiple shooting needs only the guess's first segment to complete (MultipleShooting::Solve).
  if (!multiple_ && !fill_point(x)) {
    result.status = CycleStatus::kFellFromGuess;
    result.message = "the stride from the initial guess failed: " + cost.last_failure() +
                     "; try a guess closer to a gait";
    result.strides_simulated = strides_since();
    return result;
  }

  ceres::Solver::Summary summary;
  bool at_x = false;
  double rcond = 1, scaled = 0;
  bool any_failure = false;
  std::string last_failure;
  if (multiple_) {
    cycles_internal::ShootingOutcome o = multiple_->Solve(y_base, zz, pp);
    if (o.fell_from_guess) {
      result.status = CycleStatus::kFellFromGuess;
      result.message = "the first segment's stride from the initial guess failed: " +
                       o.last_failure + "; try a guess closer to a gait";
      result.strides_simulated = strides_since();
      return result;
    }
    summary = o.summary;
    result.solver_report = summary.BriefReport();
    result.iterations = o.iterations;
    x = o.x0;
    result.segment_starts = o.starts;
    // The cycle's stride, outputs and events from the chained map at the first segment's start;
    // the residual is that of the equations solved (junctions and closing).
    at_x = fill_point(x);
    result.residuals = o.residuals;
    result.residual_names = o.residual_names;
    result.residual = MaxAbs(o.residuals);
    scaled = o.scaled_residual;
    rcond = o.rcond;
    any_failure = o.any_failure;
    last_failure = o.last_failure;
    if (!at_x) {
      scaled = std::numeric_limits<double>::infinity();
      any_failure = true;
      last_failure = "the chained strides from the first segment's start failed: " +
                     cost.last_failure();
    }
  } else {
    ceres::Problem::Options problem_options;
    problem_options.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    ceres::Problem problem(problem_options);
    problem.AddResidualBlock(&cost, nullptr, x.data());
    ceres::Solver::Options so = cycles_internal::SearchSolverOptions(options_);
    StopWhenConverged stop(cost);
    so.callbacks.push_back(&stop);
    ceres::Solve(so, &problem, &summary);
    result.solver_report = summary.BriefReport();
    result.iterations = summary.num_successful_steps + summary.num_unsuccessful_steps;

    at_x = fill_point(x);
    result.one_pass_evaluations = cost.one_pass_evaluations();
    result.one_pass_unused = cost.one_pass_evaluations() - cost.one_pass_jacobians();
    if (cost.have_jacobian()) {
      const Eigen::JacobiSVD<Eigen::MatrixXd> svd(cost.last_jacobian());
      const auto& s = svd.singularValues();
      rcond = s.size() && s[0] > 0 ? s[s.size() - 1] / s[0] : 0.0;
    }
    scaled = cost.scaled_residual();  // fill_point(x) evaluated x last
    any_failure = cost.any_failure();
    last_failure = cost.last_failure();
  }
  result.strides_simulated = strides_since();
  const std::string where = " after " + std::to_string(result.iterations) + " iterations and " +
                            std::to_string(result.strides_simulated) + " strides";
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
  } else if (any_failure) {
    result.status = CycleStatus::kStrideFailed;
    result.message = "strides failed during the search (last: " + last_failure +
                     ") and the solver found no way around; max |residual| " +
                     NumberForMessage(result.residual, 3) + where;
  } else {
    result.status = CycleStatus::kNoConvergence;
    result.message = "the solver stopped without a cycle (" + summary.message +
                     "): max |residual| " + NumberForMessage(result.residual, 3) + where;
  }

  if (result.converged() && options_.compute_floquet) {
    // `stride` is the one from x (a converged result has at_x): no need to simulate it again.
    // With the one-pass exact Jacobian, the derivatives of that stride came with it: exact
    // multipliers at the same tolerances need no integration at all.
    const SimulatorOptions fs = FloquetSensitivityOptions(map.options().simulator, options_.floquet);
    const SimulatorOptions& js = jacobian_->sensitivity_options();
    const bool same_tolerances = fs.method == js.method && fs.rtol == js.rtol &&
                                 fs.atol == js.atol && fs.max_step == js.max_step &&
                                 fs.max_steps == js.max_steps;
    const StrideDerivatives* d = at_x && same_tolerances && jacobian_->one_pass()
                                     ? jacobian_->DerivativesOf(stride)
                                     : nullptr;
    result.floquet = floquet_->Compute(result.state, zz, result.parameters, options_.floquet,
                                       at_x ? &stride : nullptr, d);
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
