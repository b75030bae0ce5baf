#include "hybridgait/continuation/limit_cycle_problem.h"

#include <cmath>
#include <limits>

#include "hybridgait/core/errors.h"

namespace hybridgait {

bool LimitCycleProblemOptions::IsValid(std::string* why) const {
  if (parameter.empty()) {
    if (why) *why = "LimitCycleProblemOptions::parameter is empty; name the continued parameter "
                    "(e.g. \"slope\")";
    return false;
  }
  if (free.size() != periodic.size() && !free.empty() && !periodic.empty()) {
    if (why) *why = "LimitCycleProblemOptions: " + std::to_string(free.size()) +
                    " free but " + std::to_string(periodic.size()) +
                    " periodic coordinates; give as many of each (or neither, for the model's "
                    "section)";
    return false;
  }
  std::string sim_why;
  if (!simulator.IsValid(&sim_why)) {
    if (why) *why = "LimitCycleProblemOptions::simulator: " + sim_why;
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
  const std::string owner = "model " + model.name();
  param_ = model.parameters().IndexOf(options_.parameter, owner);
  const std::vector<std::string>& free =
      options_.free.empty() ? model.section().free : options_.free;
  const std::vector<std::string>& periodic =
      options_.periodic.empty() ? model.section().periodic : options_.periodic;
  Require(!free.empty(), "LimitCycleProblem: model " + model.name() +
                             " declares no free section coordinates; name them in options.free");
  Require(free.size() == periodic.size(),
          "LimitCycleProblem: " + std::to_string(free.size()) + " free but " +
              std::to_string(periodic.size()) + " periodic coordinates for model " + model.name() +
              "; the continuation needs a square system: give as many of each");
  free_ = model.continuous_states().IndicesOf(free, owner);
  periodic_ = model.continuous_states().IndicesOf(periodic, owner);
  same_sets_ = free_ == periodic_;
  Require(p_.size() == model.np(), "LimitCycleProblem: " + std::to_string(p_.size()) +
                                       " parameters given; model " + model.name() + " has " +
                                       std::to_string(model.np()));
  Require(y_base_.size() == model.ny(), "LimitCycleProblem: base state has " +
                                            std::to_string(y_base_.size()) + " entries; model " +
                                            model.name() + " has " + std::to_string(model.ny()));
  Require(z_.size() == model.nz(), "LimitCycleProblem: discrete state has " +
                                       std::to_string(z_.size()) + " entries; model " +
                                       model.name() + " has " + std::to_string(model.nz()));
  model.CheckParameters(p_.data());
  sim_ = std::make_unique<Simulator>(model, options_.simulator);
  y_scratch_.resize(model.ny());
  p_scratch_ = p_;
}

LimitCycleProblem::~LimitCycleProblem() = default;

std::vector<std::string> LimitCycleProblem::UnknownNames() const {
  std::vector<std::string> names;
  for (int i : free_) names.push_back(model_.continuous_states()[i].name);
  return names;
}

std::vector<std::string> LimitCycleProblem::StateNames() const {
  return model_.continuous_states().Names();
}

Eigen::VectorXd LimitCycleProblem::Parameters(double lambda) const {
  Eigen::VectorXd p = p_;
  p(param_) = lambda;
  return p;
}

Eigen::VectorXd LimitCycleProblem::FreeCoordinates(const Eigen::VectorXd& state) const {
  Require(state.size() == model_.ny(), "LimitCycleProblem::FreeCoordinates: state has " +
                                           std::to_string(state.size()) + " entries; expected " +
                                           std::to_string(model_.ny()));
  Eigen::VectorXd x(dimension());
  for (size_t i = 0; i < free_.size(); ++i) x(static_cast<Eigen::Index>(i)) = state(free_[i]);
  return x;
}

Eigen::VectorXd LimitCycleProblem::SectionState(const Eigen::VectorXd& x, double lambda) const {
  Eigen::VectorXd y = y_base_;
  for (size_t i = 0; i < free_.size(); ++i) y(free_[i]) = x(static_cast<Eigen::Index>(i));
  const Eigen::VectorXd p = Parameters(lambda);
  model_.CompleteSection(y.data(), z_.data(), p.data(), y.data());
  return y;
}

bool LimitCycleProblem::Stride(const Eigen::VectorXd& x, double lambda) {
  if (!x.allFinite() || !std::isfinite(lambda)) return false;
  p_scratch_(param_) = lambda;
  y_scratch_ = y_base_;
  for (size_t i = 0; i < free_.size(); ++i) y_scratch_(free_[i]) = x(static_cast<Eigen::Index>(i));
  try {
    // A parameter outside the model's domain (the continuation may step there) is "no gait here",
    // a numerical outcome, not misuse: the residual fails and the step shrinks.
    model_.CheckParameters(p_scratch_.data());
    model_.CompleteSection(y_scratch_.data(), z_.data(), p_scratch_.data(), y_scratch_.data());
    if (!y_scratch_.allFinite()) return false;
    ++strides_;
    sim_->Simulate(y_scratch_, z_, p_scratch_, 1, &result_);
  } catch (const InvalidArgument&) {
    return false;
  }
  return result_.ok() && result_.strides == 1 && result_.y_final.allFinite();
}

EvalStatus LimitCycleProblem::Residual(const Eigen::VectorXd& x, double lambda,
                                       Eigen::VectorXd* residual) {
  if (!Stride(x, lambda)) return EvalStatus::kFailed;
  residual->resize(dimension());
  for (size_t i = 0; i < periodic_.size(); ++i) {
    (*residual)(static_cast<Eigen::Index>(i)) =
        result_.y_final(periodic_[i]) - y_scratch_(periodic_[i]);
  }
  return EvalStatus::kOk;
}

EvalStatus LimitCycleProblem::Multipliers(const Eigen::VectorXd& /*x*/, double /*lambda*/,
                                          const Eigen::MatrixXd& jacobian,
                                          Eigen::VectorXcd* multipliers) {
  if (!same_sets_) return EvalStatus::kNotProvided;
  *multipliers = MapMultipliersFromResidualJacobian(jacobian);
  return multipliers->allFinite() ? EvalStatus::kOk : EvalStatus::kFailed;
}

EvalStatus LimitCycleProblem::Describe(const Eigen::VectorXd& x, double lambda, PointData* data) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  data->stride_time = kNaN;
  data->speed = kNaN;
  if (!Stride(x, lambda)) {
    data->state = SectionState(x, lambda);
    return EvalStatus::kFailed;
  }
  data->state = y_scratch_;
  data->stride_time = result_.StrideEndTime(0);
  // The stride-ending event is the last one logged.
  for (int k = result_.events.size() - 1; k >= 0; --k) {
    if (!result_.events[k].ends_stride) continue;
    const Eigen::VectorXd y_minus = result_.events.y_minus(k);
    const Eigen::VectorXd z_minus = result_.events.z_minus(k);
    const std::optional<double> length =
        model_.StrideLength(y_minus.data(), z_minus.data(), p_scratch_.data());
    if (length && data->stride_time > 0) data->speed = *length / data->stride_time;
    break;
  }
  return EvalStatus::kOk;
}

}  // namespace hybridgait
