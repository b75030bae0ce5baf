// Continuation of the limit cycles (periodic gaits) of a hybrid model in one of its parameters, on
// top of the stride map (hybridgait/poincare/stride_map.h) and the cycles layer
// (hybridgait/cycles/cycle.h, floquet.h, stride_derivatives.h).
//
// The unknowns x are the stride map's free states on the Poincare section (the model's
// SectionSpec::free unless the options name others); the equations are the periodicity residual
//   F(x, lambda) = P(y(x); lambda)[periodic] - y(x)[periodic],
// where y(x) is the base state with x written in and the section completed at the current
// parameters (StrideMap::Unpack), and P is one stride (or StrideMapOptions::strides strides) of the
// hybrid simulator to the state just after the stride-ending jump map. A stride that does not
// complete (the walker falls, scuffs, no heelstrike before t_max) or a parameter outside the
// model's domain makes the residual fail cleanly (EvalStatus::kFailed): the continuation shortens
// its step, and reports lost_branch if the gait disappears.
//
// Jacobian: by the continuation's finite differences (default), or exactly (kExact) from
// sensitivities and saltation matrices (StrideSensitivity), lambda's column included. With the
// Dormand-Prince method, kExact integrates each point once: its residual comes from the same
// integration as its derivatives ([y; S] at the simulator's tolerances, error test on all of it),
// so it differs from the plain stride map's at the level of those tolerances. A residual right
// after a Jacobian (the Newton corrector's predicted point, which reuses the previous point's
// Jacobian, or the iterate that converges) is integrated plainly, since no Jacobian follows it.
// Multipliers at every point:
// - kFromJacobian (default, no extra strides): with free == periodic, F = P - x and the multipliers
//   are eig(dP/dx) = eig(F_x + I) on the free coordinates, from the Jacobian the continuation has
//   just computed; these are the non-trivial Floquet multipliers whenever the free states are the
//   section coordinates (the dependent coordinates add only zeros, SectionSpec);
// - kFloquet: the non-trivial multipliers of ComputeFloquet (fd or exact, as `hybridgait
//   find-cycle` reports them), at the cost of its strides.
//
// Multiple shooting (LimitCycleProblemOptions::shooting): the strides cut into `segments` pieces
// of whole strides, every segment's start x_k an unknown, so x = [x_0; x_1; ...; x_{N-1}]
// (N n entries, names "theta", ..., then "theta@1" for x_1, ...) and
//   F = [ end_k(x_k)[free] - x_{k+1}  (junctions k = 0..N-2) ;  end_{N-1}[periodic] - y(x_0)[periodic] ],
// segment k starting in the discrete state segment k-1 ended in (src/shooting_segments.h). The
// exact Jacobian is block bidiagonal with the closing corner, from each segment's sensitivities;
// kFromJacobian's multipliers are the eigenvalues of the product A_{N-1} ... A_0 of the segments'
// blocks (the monodromy of the whole map), kFloquet's those of the whole map at x_0. Describe
// gives the whole map's stride from x_0. Needs free == periodic with every section coordinate
// free.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "hybridgait/continuation/problem.h"
#include "hybridgait/core/model.h"
#include "hybridgait/cycles/cycle.h"
#include "hybridgait/cycles/floquet.h"
#include "hybridgait/poincare/stride_jacobian.h"
#include "hybridgait/poincare/stride_map.h"

namespace hybridgait {

enum class LimitCycleJacobian {
  kFiniteDifference,  // the continuation's finite differences of F (ContinuationOptions::fd_*)
  kExact,             // CVODES sensitivities + saltation matrices; lambda column by differences
};

enum class LimitCycleMultipliers {
  kFromJacobian,  // eig(F_x + I): free, needs free == periodic
  kFloquet,       // ComputeFloquet with LimitCycleProblemOptions::floquet
};

struct LimitCycleProblemOptions {
  // The continued parameter, by name (e.g. "slope"). Required.
  std::string parameter;
  // Simulator options, strides per map and free / periodic states by name (default: the model's
  // section). free_parameters must be empty (the continued parameter is lambda, not an unknown);
  // there must be as many periodic as free states.
  StrideMapOptions stride_map;
  LimitCycleJacobian jacobian = LimitCycleJacobian::kFiniteDifference;
  // kExact: relative central-difference step of the lambda column, h = step * max(1, |lambda|).
  double parameter_step = 1e-6;
  LimitCycleMultipliers multipliers = LimitCycleMultipliers::kFromJacobian;
  FloquetOptions floquet;  // for kFloquet
  // Periodicity by one residual over the map (kSingle) or by multiple shooting over `segments`
  // segments of stride_map.strides / segments strides each (0: one per stride); CycleOptions'
  // rules (a divisor of strides; segments only with kMultiple).
  Shooting shooting = Shooting::kSingle;
  int segments = 0;

  bool IsValid(std::string* why) const;
};

class ShootingSegments;  // multiple shooting's equations (src/shooting_segments.h)

class LimitCycleProblem : public ContinuationProblem {
 public:
  // `parameters`: all of the model's parameters in layout order (the continued one is overwritten
  // by lambda); `base_state`: the section state whose non-free coordinates are kept (e.g. the
  // model's default state); `discrete_state`: z at the start of a stride. Throws UnknownName for an
  // unknown parameter or state, InvalidArgument on invalid options, sizes or parameters. The model
  // must outlive the problem.
  LimitCycleProblem(const HybridModel& model, const LimitCycleProblemOptions& options,
                    const Eigen::VectorXd& parameters, const Eigen::VectorXd& base_state,
                    const Eigen::VectorXd& discrete_state);
  // Same, with the model's default parameters, continuous and discrete states.
  LimitCycleProblem(const HybridModel& model, const LimitCycleProblemOptions& options);
  ~LimitCycleProblem() override;

  int dimension() const override;
  std::vector<std::string> UnknownNames() const override;
  std::string ParameterName() const override { return options_.parameter; }
  // The model's continuous states (PointData::state is the full, completed section state).
  std::vector<std::string> StateNames() const override;
  // The model's stride outputs (HybridModel::outputs(): stride_time first).
  std::vector<std::string> OutputNames() const override;

  EvalStatus Residual(const Eigen::VectorXd& x, double lambda, Eigen::VectorXd* residual) override;
  EvalStatus Jacobian(const Eigen::VectorXd& x, double lambda, Eigen::MatrixXd* jacobian) override;
  EvalStatus Multipliers(const Eigen::VectorXd& x, double lambda, const Eigen::MatrixXd& jacobian,
                         Eigen::VectorXcd* multipliers) override;
  // Completed section state and the stride outputs of one application of the map (NaN if the
  // stride fails).
  EvalStatus Describe(const Eigen::VectorXd& x, double lambda, PointData* data) override;
  // Strides simulated (residuals, Jacobians, Floquet, descriptions).
  long WorkCount() const override;  // strides simulated

  // x for a full section state (its free states; with multiple shooting, only x_0's entries).
  Eigen::VectorXd FreeCoordinates(const Eigen::VectorXd& state) const;
  // x of a cycle found by FindCycle (multiple shooting: every segment's start; `fallback`'s free
  // states, repeated, if it has none).
  Eigen::VectorXd CycleUnknowns(const CycleResult& cycle, const Eigen::VectorXd& fallback) const;
  // The completed section state for x at lambda (x_0's, with multiple shooting).
  Eigen::VectorXd SectionState(const Eigen::VectorXd& x, double lambda) const;
  // The model's parameters with the continued one set to lambda.
  Eigen::VectorXd Parameters(double lambda) const;
  // Value of the continued parameter among the parameters given at construction.
  double BaseParameterValue() const;
  const HybridModel& model() const { return model_; }
  StrideMap& stride_map() { return *map_; }

  // The limit cycle at lambda from a guess of the full section state, found by the cycles layer
  // (FindCycle: Ceres, as `hybridgait find-cycle`), with this problem's stride map options and
  // shooting.
  // `options` gives the solver settings; its stride_map is replaced by this problem's. A start
  // point for Continue is FreeCoordinates(result.state) if result.converged().
  CycleResult FindCycle(const Eigen::VectorXd& state_guess, double lambda,
                        CycleOptions options = {}) const;

 private:
  // The stride from (x, lambda) into stride_; false if it failed. With `with_derivatives` (kExact
  // with Dormand-Prince) the stride and its derivatives from one integration, into stride_ and
  // one_pass_, kept for the point so that its residual, Jacobian and description share them.
  bool Stride(const Eigen::VectorXd& x, double lambda, bool with_derivatives = false);
  // Whether stride_ and one_pass_ are the one-pass stride of (x, lambda).
  bool AtOnePassPoint(const Eigen::VectorXd& x, double lambda) const;
  bool one_pass() const;
  // Multiple shooting: `evaluate` at lambda (set into p_scratch_), kFailed outside the domain.
  template <typename F>
  EvalStatus ShootingCall(F&& evaluate, double lambda);

  const HybridModel& model_;
  LimitCycleProblemOptions options_;
  int param_ = -1;
  bool same_sets_ = false;
  Eigen::VectorXd p_, y_base_, z_;
  std::unique_ptr<StrideMap> map_;
  std::unique_ptr<StrideJacobian> jacobian_;
  // kFloquet: one calculator for every step (its sensitivity memory is kept across steps).
  std::unique_ptr<class FloquetCalculator> floquet_;
  StrideResult stride_;
  Eigen::VectorXd y_, p_scratch_;
  std::vector<int> lambda_column_;  // {param_}: the Jacobian's parameter column
  // The point stride_ and one_pass_ belong to, when a one-pass Stride made them.
  StrideJacobianResult one_pass_;
  bool have_one_pass_ = false, one_pass_ok_ = false;
  Eigen::VectorXd one_pass_x_;
  double one_pass_lambda_ = 0;
  bool after_jacobian_ = false;  // the last evaluation was a Jacobian (Residual's one-pass policy)
  // Multiple shooting: the segments (null for single shooting).
  std::unique_ptr<ShootingSegments> shooting_;
};

}  // namespace hybridgait
