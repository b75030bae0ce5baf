// Derivatives of the stride map and its outputs with respect to chosen start states and
// parameters, in one place for the limit-cycle search, continuation and optimization.
//
// For a stride started from y_in (completed on the section: y_start = Complete(y_in)), with
// parameters p, this computes
//
//   d y_end   / d [y_in(states); p(params)]     (ny x n)
//   d outputs / d [y_in(states); p(params)]     (num_outputs x n)
//   d y_start / d [y_in(states); p(params)]     (ny x n; the completion's Jacobian)
//
// With `exact`, every column comes from forward sensitivities and saltation matrices
// (StrideSensitivity: state and parameter sensitivities integrated together, by CVODES or, with
// the Dormand-Prince method, as one system [y; S]; the guards' and jump maps' explicit parameter
// dependence added at every event; ApplyAndCompute: the stride and its sensitivities from one
// integration where the method allows it); the outputs follow by the chain rule
// through the stride's end points (start, pre-event, end states, duration) and p, with central
// differences of the model's cheap StrideOutputs. That needs one stride per map application;
// with more, the outputs' columns are central differences of the map. Without `exact`, every
// column is a central difference of the stride map (two strides each): states with step
// relative_step, parameters with rtol^(1/3) ParameterScale(p), which balances truncation against
// the map's integration noise on the parameter's own scale.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "hybridgait/poincare/stride_derivatives.h"
#include "hybridgait/poincare/stride_map.h"

namespace hybridgait {

// The typical size of a parameter, for finite-difference steps: max(|value|, |default|), or where
// both are 0 the width of its range capped at 1 (1 for an unbounded one).
double ParameterScale(const Variable& v, double value);

struct StrideJacobianResult {
  bool ok = false;
  std::string message;        // why not, when !ok
  Eigen::MatrixXd dyend;      // ny x n
  Eigen::MatrixXd doutputs;   // num_outputs x n
  Eigen::MatrixXd dystart;    // ny x n
};

class StrideJacobian {
 public:
  // `map` must outlive this object. Exact state columns integrate sensitivities with the map's
  // simulator tolerances (or `sensitivity_options` if given).
  StrideJacobian(StrideMap& map, bool exact, double relative_step = 1e-6);
  StrideJacobian(StrideMap& map, bool exact, double relative_step,
                 const SimulatorOptions& sensitivity_options);
  ~StrideJacobian();
  StrideJacobian(const StrideJacobian&) = delete;
  StrideJacobian& operator=(const StrideJacobian&) = delete;

  // Columns for the states `states` of y_in and the parameters `params` of p (indices), in that
  // order. `center` is map.Apply(y_in, z, p) (completed). A failed stride of the stencil or of
  // the sensitivities gives ok = false with the reason.
  void Compute(const Eigen::Ref<const Eigen::VectorXd>& y_in,
               const Eigen::Ref<const Eigen::VectorXd>& z,
               const Eigen::Ref<const Eigen::VectorXd>& p, const StrideResult& center,
               const std::vector<int>& states, const std::vector<int>& params,
               StrideJacobianResult* out);

  // map.Apply(y_in, z, p, stride) and Compute(..., *stride, ...) in one: with exact columns and the
  // Dormand-Prince method (one_pass()), from one integration of the stride with its variational
  // equations (StrideSensitivity::SimulateWithDerivatives) with the sensitivity options (their
  // tolerances, t_max and event settings; the map's unless given), so *stride differs from
  // map.Apply's at the level of those tolerances; *stride is
  // filled as map.Apply fills it (y_start, y_end, z, stride_time, outputs, the event log of the
  // model's own state). Otherwise the two, one after the other. A failed stride is a status in
  // *stride and ok = false in *out with its reason.
  void ApplyAndCompute(const Eigen::Ref<const Eigen::VectorXd>& y_in,
                       const Eigen::Ref<const Eigen::VectorXd>& z,
                       const Eigen::Ref<const Eigen::VectorXd>& p, const std::vector<int>& states,
                       const std::vector<int>& params, StrideResult* stride,
                       StrideJacobianResult* out);

  bool exact() const { return exact_; }
  // Whether ApplyAndCompute integrates each stride once: exact, with the Dormand-Prince method.
  bool one_pass() const;
  const SimulatorOptions& sensitivity_options() const { return sensitivity_options_; }
  // Strides integrated by ApplyAndCompute's one pass (they do not go through the map, so the
  // map's strides_simulated() does not count them).
  long one_pass_strides() const { return one_pass_strides_; }
  // The derivatives with respect to all of y_start (StrideSensitivity's) of the last one-pass
  // application if `stride` is that application (completed, from the same y_start, z and p),
  // else null: for exact Floquet multipliers of the point without integrating it again.
  const StrideDerivatives* DerivativesOf(const StrideResult& stride) const;

 private:
  void EnsureSensitivity(const std::vector<int>& params);
  // Compute's body; `given` (if not null) are the exact derivatives of `center`.
  void Columns(const Eigen::Ref<const Eigen::VectorXd>& y_in,
               const Eigen::Ref<const Eigen::VectorXd>& z,
               const Eigen::Ref<const Eigen::VectorXd>& p, const StrideResult& center,
               const std::vector<int>& states, const std::vector<int>& params,
               const StrideDerivatives* given, StrideJacobianResult* out);
  void ExactColumns(const Eigen::VectorXd& p, const StrideResult& center,
                    const StrideDerivatives& d, const std::vector<int>& params,
                    StrideJacobianResult* out);
  StrideMap& map_;
  bool exact_;
  double relative_step_;
  SimulatorOptions sensitivity_options_;
  std::unique_ptr<StrideSensitivity> sensitivity_;  // made for sensitivity_params_
  std::vector<int> sensitivity_params_;
  StrideResult plus_, minus_;
  StrideDerivatives two_pass_;  // Compute's
  // The last one-pass application's derivatives and where its stride started.
  StrideDerivatives one_pass_;
  bool have_one_pass_ = false;
  Eigen::VectorXd one_pass_y_, one_pass_z_, one_pass_p_;
  long one_pass_strides_ = 0;
};

}  // namespace hybridgait
