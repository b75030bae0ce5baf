// Exact derivatives of the stride map, from CVODES forward sensitivities of the flow between events
// and a saltation matrix at every event.
//
// For a stride with events k = 1..K at times t_k (t_0 = 0, the last event ends the stride), the
// flow from y_plus(k-1) at t_{k-1} to t_k is integrated again with ny forward sensitivities
// (right-hand side FlowJacobian * S; CVODES, or Dormand-Prince for that method), giving Phi_k = d y(t_k^-) / d y(t_{k-1}^+).
// With Dormand-Prince the stride can instead be simulated once with [y; S] as its state, S reset at
// every jump, and Phi_k read from its event log (SimulateWithDerivatives): one integration for the
// stride and its derivatives.
// Each intermediate event k < K applies the saltation matrix (Aizerman & Gantmacher 1958; Leine &
// Nijmeijer 2004, eq. 7.31; Muller 1995)
//
//   S_k = J + (f_plus - J f_minus) (dg/dy) / ((dg/dy) f_minus),
//
// with J = dJump/dy at y_minus, f_minus = f(y_minus), f_plus = f(y_plus), dg/dy the gradient of the
// event function at y_minus (HybridModel::JumpJacobian, FlowJacobian, EventGradient: exact, from
// the templated model code through ceres::Jet). The stride ends on the section, not at a fixed
// time, so the last event applies the Poincare form (the end time moves with the start state):
//
//   d y_end / d y_start = J_K (I - f_minus (dg/dy) / ((dg/dy) f_minus)) Phi_K S_{K-1} ... S_1 Phi_1,
//   d T / d y_start     = -(dg/dy) Phi_K S_{K-1} ... S_1 Phi_1 / ((dg/dy) f_minus).
//
// (The fixed-time monodromy matrix of classical Floquet theory is d y_end/d y_start + f_plus dT/dy:
// it differs only by a multiplier 1 along the flow instead of 0.)
// Events applied at the same time (EventRecord::simultaneous) are composed in the order they were
// applied; the end time is fixed by the first event of the final group.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "hybridgait/core/model.h"
#include "hybridgait/poincare/stride_map.h"
#include "hybridgait/sim/simulator.h"

namespace hybridgait {

// Derivatives with respect to the full start state y_start (all ny coordinates, before any
// completion of the section).
struct StrideDerivatives {
  bool ok = false;
  std::string message;            // why not, when !ok
  Eigen::MatrixXd dyend_dystart;  // ny x ny
  Eigen::RowVectorXd dtime_dystart;  // 1 x ny: d(stride time)/d y_start
  Eigen::MatrixXd dyminus_dystart;   // ny x ny: state just before the stride-ending event
  // The same with respect to the parameters given to StrideSensitivity (ny x np, 1 x np): their
  // sensitivities are integrated with the state's (df/dp by central differences of the flow
  // map), and the guards' and jump maps' explicit dependence on p enters at every event.
  Eigen::MatrixXd dyend_dp;
  Eigen::RowVectorXd dtime_dp;
  Eigen::MatrixXd dyminus_dp;
  long segments = 0;         // flow segments integrated
  long sensitivity_steps = 0;  // CVODES steps over all segments
};

// Reusable: the integrator memory is made once per instance. Not thread-safe; one per thread.
class StrideSensitivity {
 public:
  // Tolerances (rtol, atol, max_steps, max_step) come from `options`, and the method: with
  // IntegratorMethod::kDopri5 the state and its sensitivities are integrated as one system
  // [y; S] by the Dormand-Prince 5(4) integrator (one FlowJacobian call per stage, error test on
  // all of it); otherwise by CVODES (Adams + Newton with the model's exact Jacobian, staggered
  // sensitivities in the error test). On cheap right-hand sides the first costs about a third of
  // the second (BENCHMARKS.md). The model must outlive this object.
  // `parameters`: indices of parameters whose derivatives are computed as well (default none).
  StrideSensitivity(const HybridModel& model, const SimulatorOptions& options,
                    std::vector<int> parameters = {});
  ~StrideSensitivity();
  StrideSensitivity(const StrideSensitivity&) = delete;
  StrideSensitivity& operator=(const StrideSensitivity&) = delete;

  // Derivatives of the completed stride `stride` (StrideMap::Apply with status completed). A CVODES
  // failure or a grazing event ((dg/dy) f_minus = 0) gives ok = false with a message; throws
  // InvalidArgument if the stride did not complete.
  void Compute(const StrideResult& stride, StrideDerivatives* out);

  // Whether SimulateWithDerivatives is available: the Dormand-Prince method.
  bool one_pass() const;

  // The stride and its derivatives from one integration (Dormand-Prince only; throws
  // InvalidArgument otherwise): simulates `strides` strides from y_start (already completed on the
  // section) with the variational equations [y; S] as one system, S reset to [I, 0] at every
  // jump, all of it in the error test at this object's tolerances. *sim gets the simulation as the
  // simulator reports it for the model itself (event log, samples, final state: the y and z parts;
  // the counters are those of the combined integration), *out the derivatives as Compute would
  // give them for that stride, composed by the same code from the logged transition matrices. A
  // failed stride is a status in *sim and ok = false in *out. Allocates nothing after the first
  // call (into the same *sim and *out).
  void SimulateWithDerivatives(const Eigen::Ref<const Eigen::VectorXd>& y_start,
                               const Eigen::Ref<const Eigen::VectorXd>& z_start,
                               const Eigen::Ref<const Eigen::VectorXd>& p, int strides,
                               SimulationResult* sim, StrideDerivatives* out);

 private:
  struct Workspace;
  struct SegmentSource;
  struct Integration;
  struct VariationalLog;
  // The composition of a stride's derivatives from its event log (groups of simultaneous events,
  // each event relocated on the segment's own trajectory, saltation matrices, the Poincare form
  // at the end), with the flow segments' transition matrices from `source`.
  void Compose(const EventLog& log, const Eigen::Ref<const Eigen::VectorXd>& y_start,
               const Eigen::Ref<const Eigen::VectorXd>& z_start,
               const Eigen::Ref<const Eigen::VectorXd>& p, SegmentSource* source,
               StrideDerivatives* out);
  const HybridModel& model_;
  SimulatorOptions options_;
  std::unique_ptr<Workspace> ws_;
};

}  // namespace hybridgait
