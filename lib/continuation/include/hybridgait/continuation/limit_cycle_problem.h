// Continuation of the limit cycles (periodic gaits) of a hybrid model in one of its parameters.
//
// The unknowns x are the model's free coordinates on the Poincare section (SectionSpec::free, or
// the ones named in the options); the equations are the periodicity residual
//   F(x, lambda) = P(x; lambda)[periodic] - x[periodic]
// of the stride map P: from the section state built from x (the other coordinates at their base
// values, the dependent ones completed by HybridModel::CompleteSection at the current parameters),
// one stride of the hybrid simulator to the state just after the stride-ending jump map.
// A stride that does not complete (the walker falls, scuffs, no heelstrike before t_max) makes the
// residual fail cleanly (EvalStatus::kFailed): the continuation then shortens its step, and reports
// lost_branch if the gait disappears.
//
// With free == periodic (the default for every walker), F = P - x and the multipliers are the
// eigenvalues of dP/dx on the free coordinates, taken from the Jacobian that the continuation
// computes anyway (central differences through the simulator): these are the nontrivial Floquet
// multipliers; the dependent coordinates add only zero multipliers (SectionSpec).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "hybridgait/continuation/problem.h"
#include "hybridgait/core/model.h"
#include "hybridgait/sim/simulator.h"

namespace hybridgait {

struct LimitCycleProblemOptions {
  // The continued parameter, by name (e.g. "slope"). Required.
  std::string parameter;
  // Section coordinates varied and required periodic; empty: the model's SectionSpec. Must have
  // equally many entries.
  std::vector<std::string> free;
  std::vector<std::string> periodic;
  SimulatorOptions simulator;  // integrator tolerances and t_max per stride

  bool IsValid(std::string* why) const;
};

class LimitCycleProblem : public ContinuationProblem {
 public:
  // `parameters`: the model's parameters (all of them, in layout order; the continued one is
  // overwritten by lambda); `base_state`: the section state whose non-free coordinates are kept
  // (e.g. the model's default state); `discrete_state`: z at the start of a stride.
  // Throws UnknownName for an unknown parameter or coordinate, InvalidArgument on invalid options
  // or sizes. The model must outlive the problem.
  LimitCycleProblem(const HybridModel& model, const LimitCycleProblemOptions& options,
                    const Eigen::VectorXd& parameters, const Eigen::VectorXd& base_state,
                    const Eigen::VectorXd& discrete_state);
  // Same, with the model's default parameters, continuous and discrete states.
  LimitCycleProblem(const HybridModel& model, const LimitCycleProblemOptions& options);
  ~LimitCycleProblem() override;

  int dimension() const override { return static_cast<int>(free_.size()); }
  std::vector<std::string> UnknownNames() const override;
  std::string ParameterName() const override { return options_.parameter; }
  std::vector<std::string> StateNames() const override;

  EvalStatus Residual(const Eigen::VectorXd& x, double lambda, Eigen::VectorXd* residual) override;
  // eig(dP/dx) from the continuation's Jacobian when free == periodic; kNotProvided otherwise.
  EvalStatus Multipliers(const Eigen::VectorXd& x, double lambda, const Eigen::MatrixXd& jacobian,
                         Eigen::VectorXcd* multipliers) override;
  // Full section state (completed), stride time, speed = StrideLength / stride time (NaN where
  // the model defines no stride length).
  EvalStatus Describe(const Eigen::VectorXd& x, double lambda, PointData* data) override;
  long strides() const override { return strides_; }

  // x for a full section state (its free coordinates).
  Eigen::VectorXd FreeCoordinates(const Eigen::VectorXd& state) const;
  // The section state for x at lambda (completed).
  Eigen::VectorXd SectionState(const Eigen::VectorXd& x, double lambda) const;
  // The model's parameters with the continued one set to lambda.
  Eigen::VectorXd Parameters(double lambda) const;
  // Value of the continued parameter in the parameters given at construction.
  double BaseParameterValue() const { return p_(param_); }
  const HybridModel& model() const { return model_; }

 private:
  bool Stride(const Eigen::VectorXd& x, double lambda);  // into result_; false if it failed

  const HybridModel& model_;
  LimitCycleProblemOptions options_;
  int param_ = -1;
  std::vector<int> free_, periodic_;
  bool same_sets_ = false;
  Eigen::VectorXd p_, y_base_, z_;
  std::unique_ptr<Simulator> sim_;
  SimulationResult result_;
  mutable Eigen::VectorXd y_scratch_, p_scratch_;
  long strides_ = 0;
};

}  // namespace hybridgait
