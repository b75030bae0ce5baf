#include "hybridgait/continuation/limit_cycle_problem.h"

#include <cmath>
#include <limits>

#include "hybridgait/core/errors.h"
#include "hybridgait/cycles/floquet.h"
#include "hybridgait/poincare/stride_jacobian.h"
#include "shooting_segments.h"

namespace hybridgait {

bool LimitCycleProblemOptions::IsValid(std::string* why) const {
  if (parameter.empty()) {
    if (why) *why = "LimitCycleProblemOptions::parameter is empty; name the continued parameter "
                    "(e.g. \"slope\")";
    return false;
  }
  if (!stride_map.free_parameters.empty()) {
    if (why) *why = "LimitCycleProblemOptions::stride_map.free_parameters must be empty (" +
                    JoinNames(stride_map.free_parameters) +
                    " given): the continued parameter is lambda, and others stay fixed";
    return false;
  }
  if (!(parameter_step > 0 && parameter_step <= 1e-2)) {
    if (why) *why = "LimitCycleProblemOptions::parameter_step = " + std::to_string(parameter_step) +
                    " is invalid; valid: (0, 1e-2]";
    return false;
  }
  std::string sub;
  if (!stride_map.IsValid(&sub)) {
    if (why) *why = "LimitCycleProblemOptions::stride_map: " + sub;
    return false;
  }
  if (!floquet.IsValid(&sub)) {
    if (why) *why = "LimitCycleProblemOptions::floquet: " + sub;
    return false;
  }
  // The shooting rules are the cycle search's (segments a divisor of strides, only with kMultiple).
  CycleOptions search;
  search.stride_map = stride_map;
  search.shooting = shooting;
  search.segments = segments;
  if (!search.IsValid(&sub)) {
    if (why) *why = sub;
    return false;
  }
  return true;
}

LimitCycleProblem::LimitCycleProblem(const HybridModel& model,
                                     const LimitCycleProblemOptions& options)
    : LimitCycleProblem(model, options, model.DefaultParameters(), model.DefaultContinuousState(),
                        model.DefaultDiscreteState()) {}

LimitCycleProblem::LimitCycleProblem(const HybridModel& model,
                                     const LimitCycleProblemOptions& options,
                                     const Eigen::VectorXd& parameters,
                                     const Eigen::VectorXd& base_state,
                                     const Eigen::VectorXd& discrete_state)
    : model_(model), options_(options), p_(parameters), y_base_(base_state), z_(discrete_state) {
  std::string why;
  if (!options_.IsValid(&why)) throw InvalidArgument(why);
  param_ = model.parameters().IndexOf(options_.parameter, "model " + model.name());
  Require(p_.size() == model.np(), "LimitCycleProblem: " + std::to_string(p_.size()) +
                                       " parameters given; model " + model.name() + " has " +
                                       std::to_string(model.np()));
  Require(y_base_.size() == model.ny(), "LimitCycleProblem: base state has " +
                                            std::to_string(y_base_.size()) + " entries; model " +
                                            model.name() + " has " + std::to_string(model.ny()));
  Require(z_.size() == model.nz(), "LimitCycleProblem: discrete state has " +
                                       std::to_string(z_.size()) + " entries; model " +
                                       model.name() + " has " + std::to_string(model.nz()));
  Require(p_.allFinite() && y_base_.allFinite() && z_.allFinite(),
          "LimitCycleProblem: non-finite parameters or states given for model " + model.name());
  model.CheckParameters(p_.data());
  map_ = std::make_unique<StrideMap>(model, options_.stride_map);
  Require(!map_->free_states().empty(),
          "LimitCycleProblem: model " + model.name() +
              " has no free section states; name them in options.stride_map.free_states");
  Require(map_->free_states().size() == map_->periodic_states().size(),
          "LimitCycleProblem: " + std::to_string(map_->free_states().size()) + " free but " +
              std::to_string(map_->periodic_states().size()) + " periodic states for model " +
              model.name() + "; continuation needs a square system: give as many of each");
  same_sets_ = map_->free_states() == map_->periodic_states();
  if (options_.jacobian == LimitCycleJacobian::kExact) {
    jacobian_ = std::make_unique<StrideJacobian>(*map_, /*exact=*/true, options_.parameter_step);
  }
  lambda_column_ = {param_};
  if (options_.multipliers == LimitCycleMultipliers::kFloquet) {
    floquet_ = std::make_unique<FloquetCalculator>(*map_);
  }
  p_scratch_ = p_;
  if (options_.shooting == Shooting::kMultiple) {
    const int segments = options_.segments > 0 ? options_.segments : options_.stride_map.strides;
    StrideMapOptions segment_map = options_.stride_map;
    segment_map.strides = options_.stride_map.strides / segments;
    shooting_ = std::make_unique<ShootingSegments>(
        model, segment_map, segments, options_.jacobian == LimitCycleJacobian::kExact,
        options_.parameter_step, param_);
  }
}

LimitCycleProblem::~LimitCycleProblem() = default;

int LimitCycleProblem::dimension() const {
  return shooting_ ? shooting_->dimension() : map_->num_unknowns();
}

std::vector<std::string> LimitCycleProblem::UnknownNames() const {
  return shooting_ ? shooting_->UnknownNames() : map_->UnknownNames();
}

std::vector<std::string> LimitCycleProblem::StateNames() const {
  return model_.continuous_states().Names();
}

std::vector<std::string> LimitCycleProblem::OutputNames() const {
  std::vector<std::string> names;
  for (const OutputSpec& o : model_.outputs()) names.push_back(o.name);
  return names;
}

long LimitCycleProblem::WorkCount() const {
  return map_->strides_simulated() + (jacobian_ ? jacobian_->one_pass_strides() : 0) +
         (shooting_ ? shooting_->WorkCount() : 0);
}

bool LimitCycleProblem::one_pass() const { return jacobian_ && jacobian_->one_pass(); }

double LimitCycleProblem::BaseParameterValue() const { return p_(param_); }

Eigen::VectorXd LimitCycleProblem::Parameters(double lambda) const {
  Eigen::VectorXd p = p_;
  p(param_) = lambda;
  return p;
}

Eigen::VectorXd LimitCycleProblem::FreeCoordinates(const Eigen::VectorXd& state) const {
  Require(state.size() == model_.ny(), "LimitCycleProblem::FreeCoordinates: state has " +
                                           std::to_string(state.size()) + " entries; model " +
                                           model_.name() + " has " + std::to_string(model_.ny()));
  return map_->Pack(state, p_);
}

Eigen::VectorXd LimitCycleProblem::CycleUnknowns(const CycleResult& cycle,
                                                 const Eigen::VectorXd& fallback) const {
  const bool found = cycle.state.size() == model_.ny();
  const Eigen::VectorXd x0 = FreeCoordinates(found ? cycle.state : fallback);
  if (!shooting_) return x0;
  const int n = map_->num_unknowns(), segments = shooting_->segments();
  Eigen::VectorXd x(dimension());
  const bool starts = found && cycle.segment_starts.rows() == segments &&
                      cycle.segment_starts.cols() == n;
  for (int k = 0; k < segments; ++k) {
    x.segment(static_cast<Eigen::Index>(k) * n, n) =
        starts ? Eigen::VectorXd(cycle.segment_starts.row(k).transpose()) : x0;
  }
  return x;
}

Eigen::VectorXd LimitCycleProblem::SectionState(const Eigen::VectorXd& x, double lambda) const {
  Eigen::VectorXd y, p;
  map_->Unpack(x.head(map_->num_unknowns()), y_base_, z_, Parameters(lambda), &y, &p);
  return y;
}

bool LimitCycleProblem::AtOnePassPoint(const Eigen::VectorXd& x, double lambda) const {
  return have_one_pass_ && lambda == one_pass_lambda_ && x.size() == one_pass_x_.size() &&
         x == one_pass_x_;
}

bool LimitCycleProblem::Stride(const Eigen::VectorXd& x, double lambda, bool with_derivatives) {
  if (with_derivatives && AtOnePassPoint(x, lambda)) return one_pass_ok_;
  have_one_pass_ = false;  // stride_ is overwritten
  if (!x.allFinite() || !std::isfinite(lambda)) return false;
  p_scratch_(param_) = lambda;
  bool ok = false;
  try {
    // A parameter outside the model's domain (the continuation may step there) is "no gait here",
    // a numerical outcome, not misuse: the residual fails and the step shrinks.
    model_.CheckParameters(p_scratch_.data());
    if (with_derivatives) {
      const std::vector<int>& free = map_->free_states();
      y_ = y_base_;
      for (size_t j = 0; j < free.size(); ++j) y_[free[j]] = x[static_cast<Eigen::Index>(j)];
      jacobian_->ApplyAndCompute(y_, z_, p_scratch_, free, lambda_column_, &stride_, &one_pass_);
      ok = stride_.ok() && stride_.y_end.allFinite();
    } else {
      Eigen::VectorXd p;
      map_->Unpack(x, y_base_, z_, p_scratch_, &y_, &p);
      if (y_.allFinite()) {
        map_->Apply(y_, z_, p_scratch_, &stride_);
        ok = stride_.ok() && stride_.y_end.allFinite();
      }
    }
  } catch (const InvalidArgument&) {
    ok = false;
  }
  if (with_derivatives) {
    one_pass_x_ = x;
    one_pass_lambda_ = lambda;
    one_pass_ok_ = ok;
    have_one_pass_ = true;
  }
  return ok;
}

template <typename F>
EvalStatus LimitCycleProblem::ShootingCall(F&& evaluate, double lambda) {
  if (!std::isfinite(lambda)) return EvalStatus::kFailed;
  p_scratch_(param_) = lambda;
  try {
    // Outside the model's domain: no gait here, as Stride().
    model_.CheckParameters(p_scratch_.data());
    return evaluate();
  } catch (const InvalidArgument&) {
    return EvalStatus::kFailed;
  }
}

EvalStatus LimitCycleProblem::Residual(const Eigen::VectorXd& x, double lambda,
                                       Eigen::VectorXd* residual) {
  if (shooting_) return ShootingCall([&] {
    return shooting_->Residual(x, y_base_, z_, p_scratch_, residual);
  }, lambda);
  // One pass pays a residual's sensitivities even where no Jacobian follows. The Newton
  // corrector asks for none at its first evaluation after a Jacobian (the predicted point, which
  // reuses the previous point's Jacobian; or the iterate that converges); the residual that follows
  // another residual is an iterate whose Jacobian comes next. So: plain after a Jacobian, one pass
  // after a residual.
  const bool one = one_pass() && !after_jacobian_;
  after_jacobian_ = false;
  if (!Stride(x, lambda, one)) return EvalStatus::kFailed;
  const std::vector<int>& per = map_->periodic_states();
  residual->resize(static_cast<Eigen::Index>(per.size()));
  // Against the completed start state (stride_.y_start), which is what the stride started from.
  for (size_t i = 0; i < per.size(); ++i) {
    (*residual)(static_cast<Eigen::Index>(i)) = stride_.y_end(per[i]) - stride_.y_start(per[i]);
  }
  return EvalStatus::kOk;
}

EvalStatus LimitCycleProblem::Jacobian(const Eigen::VectorXd& x, double lambda,
                                       Eigen::MatrixXd* jacobian) {
  // Multiple shooting: always the segments' own blocks (exact or central differences of each).
  if (shooting_) return ShootingCall([&] {
    return shooting_->Jacobian(x, y_base_, z_, p_scratch_, jacobian);
  }, lambda);
  if (options_.jacobian != LimitCycleJacobian::kExact) return EvalStatus::kNotProvided;
  const int n = dimension();
  const std::vector<int>& free = map_->free_states();
  const std::vector<int>& per = map_->periodic_states();
  // x columns exact (sensitivities and saltation matrices, through the section's completion),
  // the lambda column too (its sensitivity integrated with the state's): StrideJacobian. One pass:
  // the derivatives of the point's own residual integration, if that was this point.
  StrideJacobianResult two_pass;
  const StrideJacobianResult* dp = &one_pass_;
  after_jacobian_ = true;
  if (one_pass()) {
    if (!Stride(x, lambda, /*with_derivatives=*/true)) return EvalStatus::kFailed;
  } else {
    if (!Stride(x, lambda)) return EvalStatus::kFailed;
    Eigen::VectorXd y_in = y_base_;
    for (int j = 0; j < n; ++j) y_in[free[static_cast<size_t>(j)]] = x[j];
    jacobian_->Compute(y_in, z_, p_scratch_, stride_, free, lambda_column_, &two_pass);
    dp = &two_pass;
  }
  const StrideJacobianResult& d = *dp;
  if (!d.ok) return EvalStatus::kFailed;
  jacobian->resize(n, n + 1);
  for (int i = 0; i < n; ++i) {
    const int r = per[static_cast<size_t>(i)];
    jacobian->row(i) = d.dyend.row(r) - d.dystart.row(r);
  }
  return jacobian->allFinite() ? EvalStatus::kOk : EvalStatus::kFailed;
}

EvalStatus LimitCycleProblem::Multipliers(const Eigen::VectorXd& x, double lambda,
                                          const Eigen::MatrixXd& jacobian,
                                          Eigen::VectorXcd* multipliers) {
  if (options_.multipliers == LimitCycleMultipliers::kFromJacobian) {
    if (!same_sets_) return EvalStatus::kNotProvided;
    *multipliers = shooting_ ? shooting_->Multipliers(jacobian)
                             : MapMultipliersFromResidualJacobian(jacobian);
    return multipliers->allFinite() ? EvalStatus::kOk : EvalStatus::kFailed;
  }
  const Eigen::VectorXd y = SectionState(x, lambda);  // x_0's, with multiple shooting
  FloquetResult f;
  try {
    // The problem's own calculator: what ComputeFloquet computes, bit for bit, without new
    // sensitivity memory per step.
    f = floquet_->Compute(y, z_, Parameters(lambda), options_.floquet);
  } catch (const InvalidArgument&) {
    return EvalStatus::kFailed;
  }
  // (The calculator's strides go through the map, so WorkCount() counts them.)
  if (!f.ok()) return EvalStatus::kFailed;
  const std::vector<std::complex<double>> mu = f.NonTrivial();
  multipliers->resize(static_cast<Eigen::Index>(mu.size()));
  for (size_t i = 0; i < mu.size(); ++i) (*multipliers)(static_cast<Eigen::Index>(i)) = mu[i];
  return EvalStatus::kOk;
}

EvalStatus LimitCycleProblem::Describe(const Eigen::VectorXd& x_all, double lambda,
                                       PointData* data) {
  // Multiple shooting: the whole map's stride from the first segment's start.
  const Eigen::VectorXd x = x_all.head(map_->num_unknowns());
  // One pass: the point's own stride if the corrector's last evaluation was this point.
  if (!(AtOnePassPoint(x, lambda) ? one_pass_ok_ : Stride(x, lambda))) {
    data->state = SectionState(x, lambda);
    data->outputs = Eigen::VectorXd::Constant(model_.num_outputs(),
                                              std::numeric_limits<double>::quiet_NaN());
    return EvalStatus::kFailed;
  }
  data->state = stride_.y_start;
  data->outputs = stride_.outputs;
  return EvalStatus::kOk;
}

CycleResult LimitCycleProblem::FindCycle(const Eigen::VectorXd& state_guess, double lambda,
                                         CycleOptions options) const {
  options.stride_map = options_.stride_map;
  options.shooting = options_.shooting;
  options.segments = options_.segments;
  return hybridgait::FindCycle(model_, state_guess, z_, Parameters(lambda), options);
}

}  // namespace hybridgait
